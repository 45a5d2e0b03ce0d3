#include "wbc/controller/reference_extrapolation.h"

#include <Eigen/Geometry>

namespace wbc {
namespace {

// Exp of the rotation vector r [rad], world axes, applied on the left: R(t) = exp(r) R(0).
Eigen::Quaterniond RotateBy(const Eigen::Vector3d& r, const Eigen::Quaterniond& q) noexcept {
  const double angle = r.norm();
  if (angle < 1e-12) return q;
  return (Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle)) * q).normalized();
}

}  // namespace

void ExtrapolateReference(double age_s, wbc::ControllerReference* ref) noexcept {
  if (!(age_s > 0.0)) return;
  const double t = age_s;
  const double half_t2 = 0.5 * t * t;
  wbc::ControllerReference& r = *ref;
  r.p_WG += r.v_WG * t + r.a_WG * half_t2;
  r.v_WG += r.a_WG * t;
  r.q_wheel += r.qd_wheel * t + r.qdd_wheel * half_t2;
  r.qd_wheel += r.qdd_wheel * t;
  r.p_WE += r.v_WE * t + r.a_WE * half_t2;
  r.v_WE += r.a_WE * t;
  // The mean rate over [0, t] of a rate changing at dw: exact about a fixed axis.
  r.R_WE = RotateBy((r.w_WE + 0.5 * t * r.dw_WE) * t, r.R_WE);
  r.w_WE += r.dw_WE * t;
  r.R_WB = RotateBy(r.w_WB_W * t, r.R_WB);
}

}  // namespace wbc
