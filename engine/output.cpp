#include "engine/output.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <hdf5.h>

namespace rb {
namespace {

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what + " failed");
}
hid_t check_id(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what + " failed");
  return id;
}

void text_attribute(hid_t obj, const std::string& name, const std::string& text) {
  hid_t type = check_id(H5Tcopy(H5T_C_S1), "type");
  check(H5Tset_size(type, std::max<std::size_t>(text.size(), 1)), "set size");
  hid_t space = check_id(H5Screate(H5S_SCALAR), "space");
  hid_t attr = check_id(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                        "attribute " + name);
  check(H5Awrite(attr, type, text.empty() ? " " : text.c_str()), "write attribute " + name);
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

// An extendible dataset of doubles: 1D (rows) or 2D (rows x width), grown along rows.
struct Growing {
  hid_t id = -1;
  hsize_t rows = 0, width = 0;  // width 0 means 1D
  std::string name;

  void create(hid_t parent, const std::string& n, hsize_t w, hsize_t chunk_rows,
              const std::string& unit) {
    name = n;
    width = w;
    const int rank = w ? 2 : 1;
    hsize_t dims[2] = {0, w}, maxd[2] = {H5S_UNLIMITED, w}, chunk[2] = {chunk_rows, w};
    hid_t space = check_id(H5Screate_simple(rank, dims, maxd), "space " + n);
    hid_t dcpl = check_id(H5Pcreate(H5P_DATASET_CREATE), "dcpl");
    check(H5Pset_chunk(dcpl, rank, chunk), "chunk " + n);
    id = check_id(H5Dcreate2(parent, n.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl,
                             H5P_DEFAULT),
                  "create dataset " + n);
    H5Pclose(dcpl);
    H5Sclose(space);
    text_attribute(id, "unit", unit);
  }

  void append(const double* data, hsize_t new_rows) {
    if (new_rows == 0) return;
    const int rank = width ? 2 : 1;
    hsize_t size[2] = {rows + new_rows, width};
    check(H5Dset_extent(id, size), "extend " + name);
    hid_t file_space = check_id(H5Dget_space(id), "space");
    hsize_t start[2] = {rows, 0}, count[2] = {new_rows, width};
    check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr),
          "select");
    hid_t mem = check_id(H5Screate_simple(rank, count, nullptr), "mem space");
    check(H5Dwrite(id, H5T_NATIVE_DOUBLE, mem, file_space, H5P_DEFAULT, data), "write " + name);
    H5Sclose(mem);
    H5Sclose(file_space);
    rows += new_rows;
  }
  void close() {
    if (id >= 0) H5Dclose(id);
    id = -1;
  }
};

struct FrameSet {
  std::string name;
  std::size_t count = 0;
  hid_t group = -1;
  Growing time;
  std::vector<Growing> fields;
  std::vector<std::string> field_units;
  std::string geom_x, geom_y;
  std::vector<double> times;
};

struct Log {
  std::string name;
  hid_t group = -1;
  std::vector<Growing> columns;
};

}  // namespace

struct ResultFile::Impl {
  hid_t file = -1, series_group = -1, frames_group = -1, logs_group = -1, static_group = -1;
  bool started = false;
  std::vector<Growing> series;
  std::vector<FrameSet> frames;
  std::vector<Log> logs;
  std::vector<double> row_buffer;  // pending series rows, row-major
};

ResultFile::ResultFile(std::filesystem::path file) : file_(std::move(file)), impl_(new Impl) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t fapl = check_id(H5Pcreate(H5P_FILE_ACCESS), "fapl");
  // SWMR needs the latest file format.
  check(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "libver");
  impl_->file = H5Fcreate(file_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (impl_->file < 0) {
    delete impl_;
    impl_ = nullptr;
    throw std::runtime_error("cannot create " + file_.string() + " (is the folder writable?)");
  }
  auto group = [&](const char* n) {
    return check_id(H5Gcreate2(impl_->file, n, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), n);
  };
  impl_->series_group = group("series");
  impl_->frames_group = group("frames");
  impl_->logs_group = group("logs");
  impl_->static_group = group("static");
}

ResultFile::~ResultFile() {
  try {
    close();
  } catch (...) {
  }
  delete impl_;
}

void ResultFile::set_text_attribute(const std::string& name, const std::string& text) {
  text_attribute(impl_->file, name, text);
}

int ResultFile::add_series_column(const std::string& name, const std::string& unit) {
  Growing g;
  g.create(impl_->series_group, name, 0, 512, unit);
  impl_->series.push_back(g);
  return static_cast<int>(impl_->series.size()) - 1;
}

int ResultFile::add_frame_set(const std::string& name, std::size_t count) {
  FrameSet fs;
  fs.name = name;
  fs.count = count;
  fs.group = check_id(H5Gcreate2(impl_->frames_group, name.c_str(), H5P_DEFAULT, H5P_DEFAULT,
                                 H5P_DEFAULT),
                      "frame group " + name);
  fs.time.create(fs.group, "time_s", 0, 64, "s");
  impl_->frames.push_back(std::move(fs));
  return static_cast<int>(impl_->frames.size()) - 1;
}

int ResultFile::add_frame_field(int set, const std::string& name, const std::string& unit) {
  auto& fs = impl_->frames.at(set);
  Growing g;
  g.create(fs.group, name, std::max<std::size_t>(fs.count, 1), 1, unit);
  fs.fields.push_back(g);
  fs.field_units.push_back(unit);
  return static_cast<int>(fs.fields.size()) - 1;
}

void ResultFile::set_frame_geometry(int set, const std::string& x_field,
                                    const std::string& y_field) {
  impl_->frames.at(set).geom_x = x_field;
  impl_->frames.at(set).geom_y = y_field;
}

int ResultFile::add_log(const std::string& name) {
  Log log;
  log.name = name;
  log.group = check_id(
      H5Gcreate2(impl_->logs_group, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name);
  impl_->logs.push_back(std::move(log));
  return static_cast<int>(impl_->logs.size()) - 1;
}

int ResultFile::add_log_column(int log, const std::string& name, const std::string& unit) {
  Growing g;
  g.create(impl_->logs.at(log).group, name, 0, 1024, unit);
  impl_->logs.at(log).columns.push_back(g);
  return static_cast<int>(impl_->logs.at(log).columns.size()) - 1;
}

void ResultFile::write_static(const std::string& name, std::span<const double> values,
                              const std::string& unit) {
  hsize_t dims[1] = {values.size()};
  hid_t space = check_id(H5Screate_simple(1, dims, nullptr), "space");
  hid_t ds = check_id(H5Dcreate2(impl_->static_group, name.c_str(), H5T_NATIVE_DOUBLE, space,
                                 H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "static " + name);
  if (!values.empty())
    check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), name);
  text_attribute(ds, "unit", unit);
  H5Dclose(ds);
  H5Sclose(space);
}

void ResultFile::start() {
  check(H5Fstart_swmr_write(impl_->file), "start SWMR write");
  impl_->started = true;
  write_xdmf();
}

std::size_t ResultFile::series_columns() const { return impl_->series.size(); }

void ResultFile::append_series(std::span<const double> row) {
  if (row.size() != impl_->series.size())
    throw std::logic_error("series row has " + std::to_string(row.size()) + " values, expected " +
                           std::to_string(impl_->series.size()));
  impl_->row_buffer.insert(impl_->row_buffer.end(), row.begin(), row.end());
}

void ResultFile::append_frame(int set, double t_s,
                              const std::vector<std::span<const double>>& fields) {
  auto& fs = impl_->frames.at(set);
  if (fields.size() != fs.fields.size())
    throw std::logic_error("frame set " + fs.name + ": wrong number of fields");
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (fields[k].size() != fs.count)
      throw std::logic_error("frame field " + fs.fields[k].name + ": wrong length");
    fs.fields[k].append(fields[k].data(), 1);
  }
  fs.time.append(&t_s, 1);  // last: a frame counts once its time is there
  fs.times.push_back(t_s);
  flush();
  write_xdmf();
}

void ResultFile::append_log(int log, const std::vector<std::span<const double>>& columns) {
  auto& lg = impl_->logs.at(log);
  if (columns.size() != lg.columns.size())
    throw std::logic_error("log " + lg.name + ": wrong number of columns");
  for (std::size_t k = 0; k < columns.size(); ++k)
    lg.columns[k].append(columns[k].data(), columns[k].size());
}

void ResultFile::flush() {
  if (!impl_ || impl_->file < 0) return;
  const std::size_t ncol = impl_->series.size();
  if (ncol && !impl_->row_buffer.empty()) {
    const std::size_t rows = impl_->row_buffer.size() / ncol;
    std::vector<double> col(rows);
    for (std::size_t c = 0; c < ncol; ++c) {
      for (std::size_t r = 0; r < rows; ++r) col[r] = impl_->row_buffer[r * ncol + c];
      impl_->series[c].append(col.data(), rows);
    }
    impl_->row_buffer.clear();
  }
  if (impl_->started) check(H5Fflush(impl_->file, H5F_SCOPE_LOCAL), "flush");
}

void ResultFile::close() {
  if (!impl_ || impl_->file < 0) return;
  flush();
  for (auto& g : impl_->series) g.close();
  for (auto& fs : impl_->frames) {
    fs.time.close();
    for (auto& f : fs.fields) f.close();
    H5Gclose(fs.group);
  }
  for (auto& lg : impl_->logs) {
    for (auto& c : lg.columns) c.close();
    H5Gclose(lg.group);
  }
  H5Gclose(impl_->series_group);
  H5Gclose(impl_->frames_group);
  H5Gclose(impl_->logs_group);
  H5Gclose(impl_->static_group);
  H5Fclose(impl_->file);
  impl_->file = -1;
}

void ResultFile::write_xdmf() {
  const std::string h5 = file_.filename().string();
  std::ostringstream os;
  os << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"2.0\">\n <Domain>\n";
  for (const auto& fs : impl_->frames) {
    if (fs.geom_x.empty()) continue;
    os << "  <Grid Name=\"" << fs.name << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (hsize_t f = 0; f < fs.time.rows; ++f) {
      os << "   <Grid Name=\"" << fs.name << "_" << f << "\" GridType=\"Uniform\">\n";
      os << "    <Time Value=\"" << fs.times[f] << "\"/>\n";
      os << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << fs.count << "\"/>\n";
      auto slab = [&](const std::string& field) {
        std::ostringstream s;
        s << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << fs.count << "\">"
          << "<DataItem Dimensions=\"3 2\" Format=\"XML\">" << f << " 0 1 1 1 " << fs.count
          << "</DataItem><DataItem Dimensions=\"" << fs.time.rows << " " << fs.count
          << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":/frames/"
          << fs.name << "/" << field << "</DataItem></DataItem>";
        return s.str();
      };
      os << "    <Geometry GeometryType=\"X_Y\">" << slab(fs.geom_x) << slab(fs.geom_y)
         << "</Geometry>\n";
      for (const auto& fld : fs.fields) {
        if (fld.name == fs.geom_x || fld.name == fs.geom_y) continue;
        os << "    <Attribute Name=\"" << fld.name << "\" Center=\"Node\">" << slab(fld.name)
           << "</Attribute>\n";
      }
      os << "   </Grid>\n";
    }
    os << "  </Grid>\n";
  }
  os << " </Domain>\n</Xdmf>\n";
  auto xmf = file_;
  xmf.replace_extension(".xmf");
  auto tmp = xmf;
  tmp += ".tmp";
  {
    std::ofstream out(tmp);
    out << os.str();
  }
  std::filesystem::rename(tmp, xmf);
}

}  // namespace rb
