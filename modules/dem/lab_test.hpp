#pragma once
// Numerical laboratory tests of the rock (the calibration tests of Lanari & Fakhimi 2015, §2.2):
// a uniaxial compression of a rectangular specimen between two platens, and a Brazilian
// (diametral compression) test of a disc. The test places seated platens (walls.hpp) on the
// specimen, drives them together at a constant strain rate after a short ramp, records the
// curves, stops the run once the load has fallen past its peak, and reports the figures.
//
// Definitions (all stresses per the unit thickness t = 1 m, compression > 0 for the uniaxial):
//   axial strain      ea = (h0 - h)/h0, h the platen separation, h0 its initial value
//   axial stress      sa = (Fy_top - Fy_bottom)/2 / w0, F the force of the disks on a platen,
//                     w0 the initial width of the specimen (extent of its disks)
//   lateral strain    el = (<ux>_right - <ux>_left)/w0, <ux> the mean x-displacement of the
//                     disks exposed on that side within the middle half of the height (an
//                     extensometer away from the platens' end restraint); > 0 for expansion
//   E, nu             secant at 50 % of the peak: E = sa50/ea50, nu = el50/ea50, at the first
//                     point of the rising branch reaching half the peak (linear interpolation);
//                     tangent values are the least-squares slopes over 10 %..50 % of the peak
//   UCS               peak axial stress
//   Brazilian         F = (Fy_top - Fy_bottom)/2, sigma_t = 2 F_f/(pi D t) (ISRM 1978), D the
//                     initial platen separation, F_f the failure load: the first maximum
//                     followed by a drop of more than failure_drop_fraction (5 %), i.e. the
//                     split; the platens are seated over the arc jaw_arc_deg (10 deg: the
//                     contact arc of the ISRM curved jaws at failure)
// Curve points are block averages over the steps of a fixed strain increment, which filters
// the step-to-step ringing of the platen force without a lag in strain.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/case.hpp"
#include "engine/stores.hpp"
#include "modules/dem/contact_law.hpp"
#include "modules/dem/packing.hpp"
#include "modules/dem/walls.hpp"

namespace rb {
class ResultFile;
}

namespace rb::dem {

struct LabCurvePoint {
  double t_s = 0, axial_strain = 0, stress_pa = 0, lateral_strain = 0, force_n_per_m = 0;
  double tensile_cracks = 0, shear_cracks = 0;
};

class LabTest {
 public:
  enum class Kind { kUniaxial, kBrazilian };

  /// Reads the `lab_test` block and adds the two platens (bottom, top) to `walls`.
  LabTest(const CaseNode& node, const DiskStore& disks, const SpecimenShape& shape,
          const ContactMaterial& rock, double density_kg_per_m3, Walls& walls);

  Kind kind() const { return kind_; }
  /// Called once per step at its end (t_s), after the forces and positions are final.
  void record(const DiskStore& disks, std::uint64_t disk_order_epoch, const Walls& walls,
              double t_s, double dt_s, std::size_t tensile_cracks, std::size_t shear_cracks);
  /// Non-empty once the load has fallen below the stop fraction of its peak.
  const std::string& stop_reason() const { return stop_reason_; }

  void declare_output(ResultFile& out);
  void sample_series(std::vector<double>& row) const;
  void write_events(ResultFile& out);
  /// The measured figures (see the definitions above); broken bonds are read from contacts.
  nlohmann::json results(const DiskStore& disks, const ContactStore& contacts) const;
  const std::vector<LabCurvePoint>& curve() const { return curve_; }
  double initial_height_m() const { return h0_; }
  double initial_width_m() const { return w0_; }

 private:
  void map_ids(const DiskStore& disks);

  Kind kind_ = Kind::kUniaxial;
  double strain_rate_ = 0.0, ramp_time_s_ = 0.0, stop_fraction_ = 0.7, record_strain_ = 2e-6;
  double jaw_arc_deg_ = 10.0, failure_drop_ = 0.05;
  std::size_t min_cracks_ = 20;
  std::size_t bottom_ = 0, top_ = 1;  // wall indices
  double h0_ = 0, w0_ = 0, xc_ = 0, yc_ = 0;
  // Lateral gauges: disk ids and initial x.
  std::vector<std::uint32_t> left_id_, right_id_;
  std::vector<double> left_x0_, right_x0_;
  std::vector<std::uint32_t> index_of_id_;
  std::uint64_t epoch_ = ~0ull;

  // Block accumulation.
  std::int64_t block_steps_ = 0, in_block_ = 0;
  LabCurvePoint sum_, last_;
  std::vector<LabCurvePoint> curve_;
  std::size_t written_ = 0;  // curve points already in the log
  std::size_t peak_ = 0;
  std::string stop_reason_;
  int log_ = -1;
};

}  // namespace rb::dem
