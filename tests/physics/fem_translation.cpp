// The drag cylinder case moving at 1212.3 m/s without gas: a uniform translation through the
// whole engine (case reading, stages, substeps, output) leaves the cylinder unstressed, its
// kinetic energy unchanged and every node displaced by v t.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/simulation.hpp"
#include "modules/fem/fem_module.hpp"
#include "modules/registry.hpp"

namespace {

TEST(FemTranslation, DragCylinderTranslatesUnstressed) {
  std::ifstream in(std::string(ROCKBLAST_SOURCE_DIR) +
                   "/configs/fem-drag-cylinder-translation.json");
  nlohmann::json doc = nlohmann::json::parse(in);
  doc["time"]["end_s"] = 20e-6;
  rb::CaseReader reader(doc);
  rb::Simulation sim(reader, rb::module_registry());
  auto& fem = dynamic_cast<rb::fem::FemModule&>(*sim.modules().at(0));
  const double dt = sim.time().dt_s;
  const int steps = static_cast<int>(std::ceil(20e-6 / dt));
  const double ke0 = fem.model().energies().kinetic;
  for (int k = 0; k < steps; ++k) sim.advance(k);
  const auto& m = fem.model();
  double worst_stress = 0.0, worst_offset = 0.0;
  for (std::size_t e = 0; e < m.elements.size(); ++e)
    for (double s : {m.elements.sxx[e], m.elements.syy[e], m.elements.sxy[e], m.elements.szz[e]})
      worst_stress = std::fmax(worst_stress, std::fabs(s));
  const double t = steps * dt;
  for (std::size_t n = 0; n < m.nodes.size(); ++n)
    worst_offset = std::fmax(worst_offset, std::hypot(m.nodes.x[n] - m.nodes.x0[n] - 1212.3 * t,
                                                      m.nodes.y[n] - m.nodes.y0[n]));
  // Round-off: positions ~0.1 m carry ~1e-17 m per step; strains ~1e-15 give ~1e-4 Pa at 21 GPa.
  EXPECT_LT(worst_stress, 1.0) << "Pa";
  EXPECT_LT(worst_offset, 1e-12) << "m";
  EXPECT_NEAR(m.energies().kinetic, ke0, 1e-12 * ke0);
  EXPECT_GT(ke0, 0.0);
}

}  // namespace
