#include "engine/fields.hpp"

#include <stdexcept>

namespace rb {
namespace {

template <class Store>
void add_store(std::map<std::string, std::vector<std::string>>& names, const std::string& store,
               Store& s, const std::map<std::string, std::vector<std::string>>& groups) {
  std::vector<std::string> all;
  s.visit_fields([&](auto name, auto&) {
    const std::string f = store + "." + std::string(name);
    names[f] = {f};
    all.push_back(f);
  });
  for (const auto& [g, fields] : groups) {
    std::vector<std::string> full;
    for (const auto& f : fields) {
      const std::string n = store + "." + f;
      if (!names.count(n))
        throw std::logic_error("field group " + store + "." + g + " lists " + n +
                               ", which the store's visit_fields does not");
      full.push_back(n);
    }
    names[store + "." + g] = full;
  }
  // "order": the store's index order, which a reordering changes for every field.
  names[store + ".order"] = all;
}

}  // namespace

FieldCatalog::FieldCatalog(Scene& scene, const std::vector<std::string>& modules)
    : modules_(modules.begin(), modules.end()) {
  add_store(names_, "disks", scene.disks,
            {{"position", {"x", "y", "theta"}},
             {"velocity", {"vx", "vy", "omega"}},
             {"force", {"fx", "fy", "torque"}},
             {"external_force", {"fx_ext", "fy_ext"}},
             {"coupling_force", {"fx_cpl", "fy_cpl", "torque_cpl"}}});
  add_store(names_, "contacts", scene.contacts,
            {{"pairs", {"i", "j", "material"}},
             {"forces", {"fn", "fs", "un_ref_m", "flags", "fx", "fy"}}});
  add_store(names_, "fem_nodes", scene.fem_nodes,
            {{"position", {"x", "y"}},
             {"velocity", {"vx", "vy"}},
             {"force", {"fx_int", "fy_int"}},
             {"external_force", {"fx_ext", "fy_ext", "fx_rct", "fy_rct"}},
             {"coupling_force", {"fx_cpl", "fy_cpl"}},
             {"work", {"work_ext", "work_int", "work_damp"}}});
  add_store(names_, "fem_elements", scene.fem_elements,
            {{"state",
              {"sxx", "syy", "sxy", "szz", "eps_p", "hg_qx", "hg_qy", "e_stress_work", "e_plastic",
               "e_hourglass", "e_viscous", "q_bulk", "ev_rate", "dt_stable", "flags"}}});
  add_store(names_, "gas", scene.gas,
            {{"position", {"x", "y"}},
             {"velocity", {"vx", "vy"}},
             {"energy", {"u"}},
             {"acceleration", {"ax", "ay"}},
             {"energy_rate", {"du"}},
             {"density", {"rho", "h", "p", "cs", "omega", "alpha", "div_v", "curl_v"}},
             {"external_force", {"fx_ext", "fy_ext"}},
             {"external_impulse", {"jx_ext", "jy_ext"}}});
}

std::vector<std::string> FieldCatalog::resolve(const std::string& name,
                                               const std::string& task) const {
  if (auto it = names_.find(name); it != names_.end()) return it->second;
  const auto dot = name.find('.');
  const std::string head = dot == std::string::npos ? name : name.substr(0, dot);
  if (dot != std::string::npos && modules_.count(head)) return {name};  // a module's resource
  std::string offered;
  for (const auto& [n, f] : names_)
    if (n.rfind(head + ".", 0) == 0) offered += (offered.empty() ? "" : ", ") + n;
  throw std::logic_error("task " + task + " declares " + name +
                         ", which is no store field, field group or resource of a module of "
                         "the case" +
                         (offered.empty() ? std::string() : "; " + head + " offers: " + offered));
}

}  // namespace rb
