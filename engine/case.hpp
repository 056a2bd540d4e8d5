#pragma once
// Strict reading of JSON case files. Every key a module reads is recorded; once the whole case
// has been read, any key that nobody read is reported as unknown, with the keys allowed at that
// place listed (so a misspelt or wrongly-unitised key such as `radius_mm` is an error, never a
// silent default). Keys named "comment" are allowed everywhere: they document the case.
// An object may hold "include": "file.json" (relative to the including file): the members of
// that file's object are merged in, those written beside the include taking precedence (e.g. a
// material block written by `rockblast calibrate`). Overrides (--set) apply before includes
// are resolved, so they may set an include too (its path still relative to the case file).
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/errors.hpp"

namespace rb {

/// Allowed interval of a number; open ends exclude the bound.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  std::string describe() const;
  bool contains(double v) const;
};
inline Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
inline Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
inline Range at_least(double v) { return {v, std::numeric_limits<double>::infinity(), false, false}; }
inline Range between(double lo, double hi) { return {lo, hi, false, false}; }
inline Range any_number() { return {}; }

class CaseReader;

/// A strict view of one JSON object inside a case.
class CaseNode {
 public:
  CaseNode(CaseReader* reader, const nlohmann::json* value, std::string path);

  const std::string& path() const { return path_; }
  bool has(const std::string& key) const;
  /// Path of a child key, e.g. "modules.dem.bond".
  std::string key_path(const std::string& key) const;

  double number(const std::string& key, Range r) const;
  double number_or(const std::string& key, double fallback, Range r) const;
  std::int64_t integer(const std::string& key, Range r) const;
  std::int64_t integer_or(const std::string& key, std::int64_t fallback, Range r) const;
  bool boolean(const std::string& key) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  std::string choice(const std::string& key, const std::vector<std::string>& allowed) const;
  std::string choice_or(const std::string& key, const std::vector<std::string>& allowed,
                        const std::string& fallback) const;
  /// An array of numbers; count 0 accepts any length (each checked against r).
  std::vector<double> numbers(const std::string& key, std::size_t count, Range r) const;
  CaseNode object(const std::string& key) const;
  std::optional<CaseNode> object_opt(const std::string& key) const;
  std::vector<CaseNode> objects(const std::string& key) const;
  /// The raw value, marked as read as a whole (nothing under it is checked further).
  const nlohmann::json& raw(const std::string& key) const;
  /// Keys of this object (for maps such as "modules"), each marked as known.
  std::vector<std::string> keys() const;

  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

 private:
  const nlohmann::json* find(const std::string& key) const;
  const nlohmann::json& require(const std::string& key) const;
  void mark(const std::string& key) const;

  CaseReader* reader_;
  const nlohmann::json* value_;
  std::string path_;
};

/// Owns the case JSON and the record of what was read.
class CaseReader {
 public:
  explicit CaseReader(nlohmann::json doc);
  static CaseReader from_file(const std::filesystem::path& file,
                              const std::vector<std::string>& overrides);

  CaseNode root() { return CaseNode(this, &doc_, ""); }
  const nlohmann::json& json() const { return doc_; }
  /// Throws InputError for the first key that no reader asked for.
  void check_all_read() const;

  // Used by CaseNode.
  void note_known(const std::string& object_path, const std::string& key);
  void note_read(const std::string& path, bool whole);

 private:
  void check_object(const nlohmann::json& obj, const std::string& path) const;

  nlohmann::json doc_;
  std::map<std::string, std::set<std::string>> known_;  // object path -> keys asked for
  std::set<std::string> read_;                          // key paths read
  std::set<std::string> whole_;                         // key paths read as raw values
};

/// Applies `a.b.c=value` to doc (value parsed as JSON, else taken as a string).
void apply_override(nlohmann::json& doc, const std::string& assignment);

}  // namespace rb
