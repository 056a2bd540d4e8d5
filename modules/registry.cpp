#include "modules/registry.hpp"

#include "modules/coupling/coupling_module.hpp"
#include "modules/dem/dem_module.hpp"
#include "modules/fem/fem_module.hpp"
#include "modules/sph/sph_module.hpp"

namespace rb {

const ModuleRegistry& module_registry() {
  static const ModuleRegistry registry = {
      {"dem", "bonded-disk rock (Lanari & Fakhimi 2015, 2.1)", &dem::make_dem_module},
      {"fem", "explicit plane-strain quadrilaterals, the copper liner (Lanari & Fakhimi 2015, 6)",
       &fem::make_fem_module},
      {"sph", "smoothed-particle gas dynamics, the detonation gas (Lanari & Fakhimi 2015, 2.2)",
       &sph::make_sph_module},
      // After the modules whose stores it couples (it checks them when it is built).
      {"coupling", "forces between modules: gas on disks (Lanari & Fakhimi 2015, 3, Eqs. 7-9)",
       &coupling::make_coupling_module},
  };
  return registry;
}

}  // namespace rb
