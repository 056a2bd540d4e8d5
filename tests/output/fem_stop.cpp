// A plastic ring that distorts stops through the command line with exit code 3, a message naming
// the element, its position and the time, and result.h5 and summary.json written up to the stop.
#include <gtest/gtest.h>
#include <hdf5.h>

#include "support/cli.hpp"
#include "support/h5.hpp"

using namespace rb::test;

namespace {

double last(hid_t file, const char* path) {
  const hsize_t n = rows(file, path);
  if (n == 0) return -1.0;
  std::vector<double> v(n);
  hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  return v.back();
}

}  // namespace

TEST(FemStop, DistortingPlasticRingExitsWithCode3AndKeepsOutput) {
  const auto dir = scratch("fem-burst");
  const auto r = run_cli("run " + source_path("configs/fem-liner-plastic-burst.json") + " --out " +
                         dir.string() + " --log warn");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("fem: element "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("centroid ("), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("is too distorted at t = "), std::string::npos) << r.output;

  ASSERT_TRUE(std::filesystem::exists(dir / "summary.json"));
  const auto s = read_json(dir / "summary.json");
  EXPECT_EQ(s["status"], "numerical_stop");
  EXPECT_NE(s["message"].get<std::string>().find("too distorted"), std::string::npos);
  const double t_stop = s["t_end_s"].get<double>();
  EXPECT_GT(t_stop, 1e-6);
  EXPECT_LT(t_stop, 50e-6) << "the ring must not survive the sustained pressure";
  // The ring took work through its inner boundary and turned most of it into plastic work and
  // kinetic energy before the stop.
  EXPECT_GT(s["modules"]["fem"]["work_j"]["inner"].get<double>(), 0.0);
  EXPECT_GT(s["modules"]["fem"]["plastic_work_j"].get<double>(), 0.0);

  ASSERT_TRUE(std::filesystem::exists(dir / "result.h5"));
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t f = H5Fopen((dir / "result.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_GE(rows(f, "/frames/fem_nodes/time_s"), 2u) << "the first frame and the one at the stop";
  EXPECT_EQ(rows(f, "/frames/fem_elements/time_s"), rows(f, "/frames/fem_nodes/time_s"));
  EXPECT_NEAR(last(f, "/frames/fem_nodes/time_s"), t_stop, 1e-12);
  EXPECT_GT(rows(f, "/series/fem.work_inner_j"), 10u);
  EXPECT_NEAR(last(f, "/series/time_s"), t_stop, 1e-12);
  H5Fclose(f);
}
