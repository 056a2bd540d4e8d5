// Gas frames in a periodic box: the solver carries particles back into the box only when it
// rebuilds its neighbour rows, and gas in uniform motion never needs one, so the frames wrap the
// positions themselves. A gas block moving at (1, 0.5) m/s crosses the unit box's edges in both
// directions; every frame must show every particle inside [0, 1)^2 with its velocity unchanged.
#include <gtest/gtest.h>
#include <hdf5.h>

#include "support/cli.hpp"
#include "support/h5.hpp"

using namespace rb::test;

TEST(SphFrames, PeriodicPositionsAreWrappedIntoTheBox) {
  const auto dir = scratch("sph_frames");
  const auto r = run_case_json(nlohmann::json::parse(R"({
  "modules": {
    "sph": {
      "materials": {"air": {"eos": "ideal_gas", "gamma": 1.4}},
      "setup": {"kind": "rectangle", "min_m": [0.0, 0.0], "max_m": [1.0, 1.0], "particles_x": 20,
                "density_kg_per_m3": 1.0, "pressure_pa": 1.0, "velocity_m_per_s": [1.0, 0.5]},
      "boundaries": {"x": {"kind": "periodic", "range_m": [0.0, 1.0]},
                     "y": {"kind": "periodic", "range_m": [0.0, 1.0]}}
    }
  },
  "time": {"end_s": 0.6, "dt_s": "auto"},
  "output": {"series_interval_s": 0.1, "frame_interval_s": 0.1}
})"),
                               dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  hid_t f = H5Fopen((dir / "out" / "result.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const auto t = read_all(f, "/frames/gas/time_s");
  const auto x = read_2d(f, "/frames/gas/x_m"), y = read_2d(f, "/frames/gas/y_m");
  const auto vx = read_2d(f, "/frames/gas/vx_m_per_s");
  H5Fclose(f);
  ASSERT_GE(t.size(), 6u);
  ASSERT_EQ(x.size(), t.size() * 480u) << "20 x 24 hexagonal lattice, 480 particles";
  ASSERT_EQ(x.size(), y.size());
  ASSERT_EQ(x.size(), vx.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    ASSERT_GE(x[k], 0.0) << "entry " << k;
    ASSERT_LT(x[k], 1.0) << "entry " << k;
    ASSERT_GE(y[k], 0.0) << "entry " << k;
    ASSERT_LT(y[k], 1.0) << "entry " << k;
    ASSERT_NEAR(vx[k], 1.0, 1e-9) << "entry " << k;
  }
  // The gas has moved 0.6 m along x, so many particles crossed the box's edge: the wrap was needed.
  const auto s = read_json(dir / "out" / "summary.json");
  EXPECT_EQ(s["status"], "completed") << s.dump();
}
