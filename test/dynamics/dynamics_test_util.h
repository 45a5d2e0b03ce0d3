#pragma once
// Shared helpers of the dynamics tests: the TowrISIR model, deterministic random states and a
// central finite difference with an error bound derived from its step size.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "wbc/model.h"

namespace wbcd::test {

inline const wbc::Model& Towrisir() {
  static const wbc::Model model =
      wbc::Model::FromUrdfFile(std::string(WBCD_SOURCE_DIR) + "/config/towrisir.urdf");
  return model;
}

struct State {
  Eigen::VectorXd q;
  Eigen::VectorXd v;
};

/// A random state: base position in a 1 m box, a uniformly random orientation, joints in
/// [-1.5, 1.5] rad, velocities in [-2, 2] (rad/s, m/s). Deterministic for a given generator.
inline State RandomState(const wbc::Model& model, std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  State s;
  s.q.resize(model.nq());
  s.v.resize(model.nv());
  for (int i = 0; i < 3; ++i) s.q(i) = 0.5 * unit(*rng);
  Eigen::Quaterniond quat(normal(*rng), normal(*rng), normal(*rng), normal(*rng));
  quat.normalize();
  s.q(3) = quat.x();
  s.q(4) = quat.y();
  s.q(5) = quat.z();
  s.q(6) = quat.w();
  for (int i = 7; i < model.nq(); ++i) s.q(i) = 1.5 * unit(*rng);
  for (int i = 0; i < model.nv(); ++i) s.v(i) = 2.0 * unit(*rng);
  return s;
}

/// Central difference of f at t = 0 with step h, and a bound on its error:
///   |fd - f'(0)| <= h^2/6 |f'''| (truncation) + eps |f| / h (rounding of f)
/// with |f'''| estimated by the 5-point stencil at step 10 h, and safety factors 4 on both.
/// `rounding_scale` is the size of the terms f sums (its rounding error is eps times that); by
/// default |f| itself, which is right unless f cancels large terms.
struct FiniteDifference {
  Eigen::VectorXd derivative;
  double bound = 0.0;
};

inline FiniteDifference CentralDifference(const std::function<Eigen::VectorXd(double)>& f, double h,
                                          double rounding_scale = 0.0) {
  const Eigen::VectorXd fp = f(h);
  const Eigen::VectorXd fm = f(-h);
  const double H = 10.0 * h;
  const Eigen::VectorXd third = (f(2 * H) - 2.0 * f(H) + 2.0 * f(-H) - f(-2 * H)) / (2 * H * H * H);
  FiniteDifference out;
  out.derivative = (fp - fm) / (2.0 * h);
  const double eps = std::numeric_limits<double>::epsilon();
  const double scale =
      std::max({fp.lpNorm<Eigen::Infinity>(), fm.lpNorm<Eigen::Infinity>(), rounding_scale, 1.0});
  out.bound = 4.0 * (h * h / 6.0) * third.lpNorm<Eigen::Infinity>() + 4.0 * eps * scale / h;
  return out;
}

}  // namespace wbcd::test
