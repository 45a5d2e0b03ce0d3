#include "wbc/qp/kkt.h"

#include <algorithm>
#include <cmath>

namespace wbc::qp {
namespace {

// Complementarity of one two-sided constraint with value v in [l, u] and multiplier z.
double Complementarity(double v, double l, double u, double z) {
  const double z_upper = std::max(z, 0.0);
  const double z_lower = std::max(-z, 0.0);
  const double upper = std::isfinite(u) ? z_upper * std::abs(u - v) : z_upper;
  const double lower = std::isfinite(l) ? z_lower * std::abs(v - l) : z_lower;
  return std::max(upper, lower);
}

double Violation(double v, double l, double u) { return std::max({0.0, l - v, v - u}); }

}  // namespace

double KktResiduals::max() const noexcept {
  return std::max({stationarity, primal_feasibility, complementarity});
}

KktResiduals ComputeKktResiduals(const QpProblem& p, const QpResult& r) {
  KktResiduals k;
  const Eigen::VectorXd grad =
      p.H * r.x + p.g + p.Aeq.transpose() * r.y_eq + p.A.transpose() * r.z_ineq + r.z_bounds;
  k.stationarity = grad.size() > 0 ? grad.cwiseAbs().maxCoeff() : 0.0;
  const Eigen::VectorXd eq = p.Aeq * r.x - p.beq;
  k.primal_feasibility = eq.size() > 0 ? eq.cwiseAbs().maxCoeff() : 0.0;
  const Eigen::VectorXd ax = p.A * r.x;
  for (Eigen::Index i = 0; i < ax.size(); ++i) {
    k.primal_feasibility = std::max(k.primal_feasibility, Violation(ax(i), p.lA(i), p.uA(i)));
    k.complementarity =
        std::max(k.complementarity, Complementarity(ax(i), p.lA(i), p.uA(i), r.z_ineq(i)));
  }
  for (Eigen::Index j = 0; j < r.x.size(); ++j) {
    k.primal_feasibility = std::max(k.primal_feasibility, Violation(r.x(j), p.lb(j), p.ub(j)));
    k.complementarity =
        std::max(k.complementarity, Complementarity(r.x(j), p.lb(j), p.ub(j), r.z_bounds(j)));
  }
  return k;
}

}  // namespace wbc::qp
