#pragma once
// Exact solution of the Riemann problem for the 1D Euler equations of an ideal gas with one
// gamma on both sides (Toro 2009, "Riemann Solvers and Numerical Methods for Fluid Dynamics",
// 3rd ed., Ch. 4): Newton iteration on the pressure function (Sec. 4.3) and sampling of the
// wave pattern (Sec. 4.5), including vacuum right/left states and vacuum generation (Sec. 4.6).
namespace rb::sph::exact {

struct Primitive {
  double rho = 0.0;
  double u = 0.0;
  double p = 0.0;
};

class RiemannSolution {
 public:
  /// Throws std::invalid_argument for negative density or pressure, or gamma <= 1.
  RiemannSolution(Primitive left, Primitive right, double gamma);

  /// State at similarity coordinate s = (x - x0) / t.
  Primitive sample(double s) const;

  double p_star() const { return p_star_; }
  double u_star() const { return u_star_; }
  bool vacuum_generated() const { return vacuum_; }

  /// Speeds of the outermost wave fronts (left head, right head), for placing windows.
  double left_front_speed() const;
  double right_front_speed() const;

 private:
  double pressure_function(double p, const Primitive& k, double c, double& dfdp) const;
  Primitive sample_side(double s, bool left) const;

  Primitive l_, r_;
  double g_, cl_, cr_;
  double p_star_ = 0.0, u_star_ = 0.0;
  bool vacuum_ = false;
};

}  // namespace rb::sph::exact
