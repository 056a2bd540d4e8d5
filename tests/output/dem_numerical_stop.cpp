// An unstable step forced on purpose must end in a clean numerical stop: exit code 3, a message
// naming the disk, its position and the time, and everything written until then kept.
#include <gtest/gtest.h>

#include <hdf5.h>

#include "support/cli.hpp"

using namespace rb::test;

TEST(NumericalStop, ForcedUnstableStepStopsCleanlyWithOutputKept) {
  const auto dir = scratch("unstable");
  // Six times the critical step of the small case: central differences diverge.
  const auto r = run_cli("run " + source_path("configs/blast-pulse-small.json") + " --out " +
                         dir.string() + " --set time.dt_s=2e-7 --set time.force_dt=true");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("dem: disk "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the integration is unstable"), std::string::npos) << r.output;
  const auto s = read_json(dir / "summary.json");
  EXPECT_EQ(s["status"], "numerical_stop");
  EXPECT_NE(s["message"].get<std::string>().find(" at t = "), std::string::npos);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t f = H5Fopen((dir / "result.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  hid_t d = H5Dopen2(f, "/frames/disks/time_s", H5P_DEFAULT);
  ASSERT_GE(d, 0);
  hid_t sp = H5Dget_space(d);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(sp, &n, nullptr);
  EXPECT_GE(n, 2u) << "the first frame and the frame at the stop";
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);
}
