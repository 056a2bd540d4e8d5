#include "engine/case.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace rb {
namespace {

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string show(const nlohmann::json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string type_name(const nlohmann::json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

// The unit suffix of an SI key name, e.g. "_m" of "radius_m".
std::string stem(const std::string& key) {
  const auto p = key.rfind('_');
  return p == std::string::npos ? key : key.substr(0, p);
}

std::string fmt_number(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

// Replaces every object's "include": "file.json" by the members of that JSON object (path
// relative to the including file); members written beside the include win.
void resolve_includes(nlohmann::json& node, const std::filesystem::path& dir,
                      const std::string& path, int depth) {
  if (node.is_object()) {
    if (auto it = node.find("include"); it != node.end()) {
      const std::string where = join(path, "include");
      if (!it->is_string())
        throw InputError(where + ": must be the name of a JSON file, got " + show(*it));
      if (depth > 8) throw InputError(where + ": includes nested more than 8 deep (a cycle?)");
      const std::filesystem::path file = dir / it->get<std::string>();
      std::ifstream in(file);
      if (!in) throw InputError(where + ": cannot open " + file.string());
      nlohmann::json inc;
      try {
        inc = nlohmann::json::parse(in, nullptr, true, /*ignore_comments=*/false);
      } catch (const nlohmann::json::parse_error& e) {
        throw InputError(where + ": " + file.string() + " is not valid JSON (" + e.what() + ")");
      }
      if (!inc.is_object())
        throw InputError(where + ": " + file.string() + " must hold a JSON object {...}");
      resolve_includes(inc, file.parent_path(), path, depth + 1);
      node.erase("include");
      for (auto& [k, v] : inc.items())
        if (!node.contains(k)) node[k] = v;
    }
    for (auto& [k, v] : node.items()) resolve_includes(v, dir, join(path, k), depth);
  } else if (node.is_array()) {
    for (std::size_t k = 0; k < node.size(); ++k)
      resolve_includes(node[k], dir, path + "[" + std::to_string(k) + "]", depth);
  }
}

}  // namespace

std::string Range::describe() const {
  const bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (lo && hi)
    return std::string(min_open ? "in (" : "in [") + fmt_number(min) + ", " + fmt_number(max) +
           (max_open ? ")" : "]");
  if (lo) return std::string(min_open ? "> " : ">= ") + fmt_number(min);
  if (hi) return std::string(max_open ? "< " : "<= ") + fmt_number(max);
  return "a finite number";
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

CaseNode::CaseNode(CaseReader* reader, const nlohmann::json* value, std::string path)
    : reader_(reader), value_(value), path_(std::move(path)) {}

std::string CaseNode::key_path(const std::string& key) const { return join(path_, key); }

bool CaseNode::has(const std::string& key) const {
  reader_->note_known(path_, key);
  return find(key) != nullptr;
}

const nlohmann::json* CaseNode::find(const std::string& key) const {
  if (!value_->is_object()) return nullptr;
  auto it = value_->find(key);
  return it == value_->end() ? nullptr : &*it;
}

void CaseNode::mark(const std::string& key) const {
  reader_->note_known(path_, key);
  reader_->note_read(key_path(key), false);
}

const nlohmann::json& CaseNode::require(const std::string& key) const {
  reader_->note_known(path_, key);
  const auto* v = find(key);
  if (!v) fail(key, "missing required key; add it to the case file");
  mark(key);
  return *v;
}

void CaseNode::fail(const std::string& key, const std::string& message) const {
  throw InputError(key_path(key) + ": " + message);
}

double CaseNode::number(const std::string& key, Range r) const {
  const auto& v = require(key);
  if (!v.is_number()) fail(key, "must be a number " + r.describe() + ", got " + show(v));
  const double d = v.get<double>();
  if (!r.contains(d)) fail(key, "must be " + r.describe() + ", got " + show(v));
  return d;
}

double CaseNode::number_or(const std::string& key, double fallback, Range r) const {
  reader_->note_known(path_, key);
  return find(key) ? number(key, r) : fallback;
}

std::int64_t CaseNode::integer(const std::string& key, Range r) const {
  const auto& v = require(key);
  if (!v.is_number_integer() && !(v.is_number() && v.get<double>() == std::floor(v.get<double>())))
    fail(key, "must be an integer " + r.describe() + ", got " + show(v));
  const double d = v.get<double>();
  if (!r.contains(d)) fail(key, "must be an integer " + r.describe() + ", got " + show(v));
  return static_cast<std::int64_t>(d);
}

std::int64_t CaseNode::integer_or(const std::string& key, std::int64_t fallback, Range r) const {
  reader_->note_known(path_, key);
  return find(key) ? integer(key, r) : fallback;
}

bool CaseNode::boolean(const std::string& key) const {
  const auto& v = require(key);
  if (!v.is_boolean()) fail(key, "must be true or false, got " + show(v));
  return v.get<bool>();
}

bool CaseNode::boolean_or(const std::string& key, bool fallback) const {
  reader_->note_known(path_, key);
  return find(key) ? boolean(key) : fallback;
}

std::string CaseNode::string(const std::string& key) const {
  const auto& v = require(key);
  if (!v.is_string()) fail(key, "must be a string, got " + type_name(v) + " " + show(v));
  return v.get<std::string>();
}

std::string CaseNode::string_or(const std::string& key, const std::string& fallback) const {
  reader_->note_known(path_, key);
  return find(key) ? string(key) : fallback;
}

std::string CaseNode::choice(const std::string& key, const std::vector<std::string>& allowed) const {
  const std::string s = string(key);
  for (const auto& a : allowed)
    if (a == s) return s;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
  fail(key, "must be one of " + list + ", got \"" + s + "\"");
}

std::string CaseNode::choice_or(const std::string& key, const std::vector<std::string>& allowed,
                                const std::string& fallback) const {
  reader_->note_known(path_, key);
  return find(key) ? choice(key, allowed) : fallback;
}

std::vector<double> CaseNode::numbers(const std::string& key, std::size_t count, Range r) const {
  const auto& v = require(key);
  if (!v.is_array()) fail(key, "must be an array of numbers, got " + show(v));
  if (count && v.size() != count)
    fail(key, "must have " + std::to_string(count) + " numbers, got " + std::to_string(v.size()));
  std::vector<double> out;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!v[k].is_number() || !r.contains(v[k].get<double>()))
      fail(key, "element " + std::to_string(k) + " must be " + r.describe() + ", got " + show(v[k]));
    out.push_back(v[k].get<double>());
  }
  reader_->note_read(key_path(key), true);
  return out;
}

CaseNode CaseNode::object(const std::string& key) const {
  const auto& v = require(key);
  if (!v.is_object()) fail(key, "must be an object {...}, got " + type_name(v));
  return CaseNode(reader_, &v, key_path(key));
}

std::optional<CaseNode> CaseNode::object_opt(const std::string& key) const {
  reader_->note_known(path_, key);
  if (!find(key)) return std::nullopt;
  return object(key);
}

std::vector<CaseNode> CaseNode::objects(const std::string& key) const {
  const auto& v = require(key);
  if (!v.is_array()) fail(key, "must be an array of objects, got " + type_name(v));
  std::vector<CaseNode> out;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const std::string p = key_path(key) + "[" + std::to_string(k) + "]";
    if (!v[k].is_object()) throw InputError(p + ": must be an object {...}, got " + show(v[k]));
    reader_->note_read(p, false);
    out.emplace_back(reader_, &v[k], p);
  }
  return out;
}

const nlohmann::json& CaseNode::raw(const std::string& key) const {
  const auto& v = require(key);
  reader_->note_read(key_path(key), true);
  return v;
}

std::vector<std::string> CaseNode::keys() const {
  std::vector<std::string> out;
  if (!value_->is_object()) return out;
  for (auto it = value_->begin(); it != value_->end(); ++it) {
    if (it.key() == "comment") continue;
    reader_->note_known(path_, it.key());
    out.push_back(it.key());
  }
  return out;
}

CaseReader::CaseReader(nlohmann::json doc) : doc_(std::move(doc)) {
  if (!doc_.is_object()) throw InputError("case: the top level must be a JSON object {...}");
}

CaseReader CaseReader::from_file(const std::filesystem::path& file,
                                 const std::vector<std::string>& overrides) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open the case file");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in, nullptr, true, /*ignore_comments=*/false);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file.string() + ": not valid JSON (" + e.what() + ")");
  }
  // Overrides first, so that one may set an include, or a key beside one (which then wins).
  for (const auto& o : overrides) apply_override(doc, o);
  resolve_includes(doc, file.parent_path(), "", 0);
  return CaseReader(std::move(doc));
}

void CaseReader::note_known(const std::string& object_path, const std::string& key) {
  known_[object_path].insert(key);
}

void CaseReader::note_read(const std::string& path, bool whole) {
  read_.insert(path);
  if (whole) whole_.insert(path);
}

void CaseReader::check_all_read() const { check_object(doc_, ""); }

void CaseReader::check_object(const nlohmann::json& obj, const std::string& path) const {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (it.key() == "comment") continue;
    const std::string p = join(path, it.key());
    if (!read_.count(p)) {
      std::string msg = p + ": unknown key";
      auto k = known_.find(path);
      if (k != known_.end() && !k->second.empty()) {
        for (const auto& cand : k->second)
          if (stem(cand) == stem(it.key()) && cand != it.key()) {
            msg += " (did you mean \"" + cand + "\"? values are SI, the unit is in the name)";
            break;
          }
        std::string list;
        for (const auto& cand : k->second) list += (list.empty() ? "" : ", ") + cand;
        msg += "; allowed here: " + list;
      }
      throw InputError(msg);
    }
    if (whole_.count(p)) continue;
    if (it->is_object()) check_object(*it, p);
    if (it->is_array())
      for (std::size_t k = 0; k < it->size(); ++k)
        if ((*it)[k].is_object()) check_object((*it)[k], p + "[" + std::to_string(k) + "]");
  }
}

void apply_override(nlohmann::json& doc, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment + ": expected key.path=value, e.g. time.end_s=1e-5");
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error&) {
    value = text;  // a bare word is a string
  }
  nlohmann::json* node = &doc;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
    if (part.empty()) throw InputError("--set " + assignment + ": empty key segment");
    if (node->is_array()) {
      std::size_t idx = 0;
      try {
        idx = std::stoul(part);
      } catch (...) {
        throw InputError("--set " + key + ": '" + part + "' must be an array index");
      }
      if (idx >= node->size()) throw InputError("--set " + key + ": index " + part + " out of range");
      node = &(*node)[idx];
    } else {
      if (!node->is_object()) *node = nlohmann::json::object();
      node = &(*node)[part];
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  *node = value;
}

}  // namespace rb
