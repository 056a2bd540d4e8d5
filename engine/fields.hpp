#pragma once
// The names a task may declare it reads, writes or accumulates (StepGraph::build checks them):
//  - "store.field" for every field a store's visit_fields lists ("disks.x", "gas.fx_ext");
//  - a store's groups, each standing for the fields it lists ("disks.position" = x, y, theta);
//  - "module.resource" for state a module of the case keeps to itself ("dem.crack_log").
// A name that is none of these is an error at graph build, so a typo cannot silently turn off
// the conflict checks; conflicts are checked on the fields the names stand for.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "engine/scene.hpp"

namespace rb {

class FieldCatalog {
 public:
  /// The stores' fields and groups, and the resources of the named modules.
  FieldCatalog(Scene& scene, const std::vector<std::string>& modules);
  /// The fields a declared name stands for (itself, for a field or a resource). Throws
  /// std::logic_error naming the task and listing what the store offers if it is unknown.
  std::vector<std::string> resolve(const std::string& name, const std::string& task) const;

 private:
  std::map<std::string, std::vector<std::string>> names_;  // declared name -> fields
  std::set<std::string> modules_;
};

}  // namespace rb
