#pragma once
// result.h5: the HDF5 file of a run, written in single-writer/multiple-reader (SWMR) mode so
// that it stays readable at every moment, also when the run is killed: everything is declared
// before start(), then rows and frames are appended to extendible datasets and flushed.
//   /series/<column>         one value per sampled step (time_s first)
//   /frames/<set>/time_s     one value per frame;  /frames/<set>/<field>  (frame, item)
//   /logs/<log>/<column>     event tables (e.g. the crack log), one value per event
//   /static/<name>           arrays written once (e.g. disk ids)
// Beside it, result.xmf lets ParaView open each frame set as points carrying their fields.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace rb {

class ResultFile {
 public:
  explicit ResultFile(std::filesystem::path file);
  ~ResultFile();
  ResultFile(const ResultFile&) = delete;
  ResultFile& operator=(const ResultFile&) = delete;

  // ---- layout, before start() ----
  void set_text_attribute(const std::string& name, const std::string& text);
  int add_series_column(const std::string& name, const std::string& unit);
  int add_frame_set(const std::string& name, std::size_t count);
  int add_frame_field(int set, const std::string& name, const std::string& unit);
  /// Fields giving the point positions of a frame set (for the XDMF description).
  void set_frame_geometry(int set, const std::string& x_field, const std::string& y_field);
  int add_log(const std::string& name);
  int add_log_column(int log, const std::string& name, const std::string& unit);
  void write_static(const std::string& name, std::span<const double> values,
                    const std::string& unit);
  void start();

  // ---- running ----
  std::size_t series_columns() const;
  void append_series(std::span<const double> row);
  /// fields in the order they were added to the set, each `count` long.
  void append_frame(int set, double t_s, const std::vector<std::span<const double>>& fields);
  /// columns in the order they were added to the log, all the same length.
  void append_log(int log, const std::vector<std::span<const double>>& columns);
  void flush();
  void close();
  const std::filesystem::path& path() const { return file_; }

 private:
  struct Impl;
  std::filesystem::path file_;
  Impl* impl_;
  void write_xdmf();
};

}  // namespace rb
