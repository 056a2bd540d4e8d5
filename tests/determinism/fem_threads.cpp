// Bit-identical FEM state on 1 and 2 threads and on rerun: a plastic ring large enough for many
// parallel tasks and several reduction chunks (8 x 1200 elements), under a sudden 15 GPa.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstdint>
#include <cstring>
#include <string_view>

#include "modules/fem/driver.hpp"
#include "modules/fem/mesh.hpp"
#include "modules/fem/model.hpp"

namespace rb::fem {
namespace {

// FNV-1a over the bytes of every stored field.
struct Hasher {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ c[k]) * 1099511628211ull;
  }
  template <class T>
  void operator()(std::string_view, const std::vector<T>& v) {
    bytes(v.data(), v.size() * sizeof(T));
  }
};

std::uint64_t run_ring(int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  RingSpec ring;
  ring.inner_radius_m = 5.25e-3 / 2;
  ring.outer_radius_m = 6.45e-3 / 2;
  ring.elements_through = 8;
  ring.elements_around = 1200;
  const Mesh mesh = make_ring(ring);
  Model model(mesh, {make_material(MaterialKind::kJ2Plastic, 8960.0, 119e9, 0.34, 440e6)});
  model.add_pressure(mesh.edge_sets.at("inner"), TimeHistory::constant(15e9));
  model.add_support(mesh.edge_sets.at("outer"), 1.11e13, 1.05e7);
  model.initialize(0.0);
  std::int64_t steps = 0;
  double t = 0.0;
  while (steps < 300) {
    const double dt = model.critical_dt_s();
    model.step(t, dt);
    t += dt;
    model.check_health(t);
    ++steps;
  }
  Hasher h;
  model.nodes.visit_fields(h);
  model.elements.visit_fields(h);
  const Energies en = model.energies();
  h.bytes(&en, sizeof en);
  h.bytes(&t, sizeof t);
  return h.h;
}

TEST(FemDeterminism, SameStateOnOneAndTwoThreads) {
  const std::uint64_t one = run_ring(1);
  const std::uint64_t two = run_ring(2);
  const std::uint64_t again = run_ring(2);
  EXPECT_EQ(one, two);
  EXPECT_EQ(two, again);
}

}  // namespace
}  // namespace rb::fem
