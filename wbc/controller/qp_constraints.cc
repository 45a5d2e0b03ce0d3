#include "wbc/controller/qp_constraints.h"

#include <cmath>
#include <limits>

#include "wbc/errors.h"

namespace wbc {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

QpConstraints::QpConstraints(const ConstraintSettings& settings, int num_contacts)
    : settings_(settings),
      na_(static_cast<int>(settings.tau_max.size())),
      num_contacts_(num_contacts) {
  WBC_DEMAND(num_contacts >= 0 && num_contacts <= kMaxContacts);
  WBC_DEMAND(settings.q_lower.size() == na_ && settings.q_upper.size() == na_ &&
             settings.qd_max.size() == na_);
  WBC_DEMAND(settings.horizon_s > 0.0);
  WBC_DEMAND(settings.friction_margin >= 0.0 && settings.friction_margin < 1.0);
  for (int j = 0; j < na_; ++j) {
    if (std::isfinite(settings.q_lower(j)) || std::isfinite(settings.q_upper(j))) {
      limited_joints_.push_back(j);
    }
  }
}

qp::QpDimensions QpConstraints::dims() const {
  return {na_, 0, position_rows() + na_ + kRowsPerContact * num_contacts_};
}

void QpConstraints::Fill(const Eigen::Ref<const Eigen::VectorXd>& q_joints,
                         const Eigen::Ref<const Eigen::VectorXd>& qd_joints,
                         const ContactElimination& contacts,
                         const std::array<bool, kMaxContacts>& in_contact,
                         const std::array<Eigen::Matrix3d, kMaxContacts>& R_WC,
                         qp::QpProblem* problem) const noexcept {
  const double dt = settings_.horizon_s;
  const auto& Aq_T = contacts.Aq_T();  // qdd = Aq' tau + Bq, rows 6.. are the joints
  const auto& Bq = contacts.Bq();
  qp::QpProblem& p = *problem;
  // Position rows: qdd_j in [2 (q_min - q - qd dt) / dt^2, 2 (q_max - q - qd dt) / dt^2].
  for (int r = 0; r < position_rows(); ++r) {
    const int j = limited_joints_[static_cast<std::size_t>(r)];
    const double drift = q_joints(j) + qd_joints(j) * dt;
    double lo = 2.0 * (settings_.q_lower(j) - drift) / (dt * dt);
    double hi = 2.0 * (settings_.q_upper(j) - drift) / (dt * dt);
    // Beyond a limit: allow any acceleration back towards the range.
    if (lo > 0.0 && q_joints(j) < settings_.q_lower(j)) hi = kInf;
    if (hi < 0.0 && q_joints(j) > settings_.q_upper(j)) lo = -kInf;
    if (lo > hi) lo = hi = 0.5 * (lo + hi);
    // A joint that reaches its limit too fast to stop within one horizon would make the row
    // ask for a deceleration no torque can give, and the whole QP infeasible. The row never
    // asks for more than the joint's own torque can brake with (brake_torque_fraction of its
    // limit, through the diagonal of the constrained dynamics): it then overshoots by a little
    // and the rule above brings it back, instead of the controller failing (docs/controller.md,
    // "Constraints").
    const double brake =
        settings_.brake_torque_fraction * std::abs(Aq_T(6 + j, j)) * settings_.tau_max(j);
    lo = std::min(lo, brake);
    hi = std::max(hi, -brake);
    p.A.row(r) = Aq_T.row(6 + j);
    p.lA(r) = lo - Bq(6 + j);
    p.uA(r) = hi - Bq(6 + j);
  }
  // Velocity rows: qdd_j in [(-qd_max - qd) / dt, (qd_max - qd) / dt].
  for (int j = 0; j < na_; ++j) {
    const int r = velocity_row(j);
    double lo = (-settings_.qd_max(j) - qd_joints(j)) / dt;
    double hi = (settings_.qd_max(j) - qd_joints(j)) / dt;
    if (lo > 0.0) hi = kInf;  // faster than the limit downwards: only slow down is required
    if (hi < 0.0) lo = -kInf;
    // As for the position rows: never more deceleration than the joint's own torque gives.
    const double brake =
        settings_.brake_torque_fraction * std::abs(Aq_T(6 + j, j)) * settings_.tau_max(j);
    lo = std::min(lo, brake);
    hi = std::max(hi, -brake);
    p.A.row(r) = Aq_T.row(6 + j);
    p.lA(r) = lo - Bq(6 + j);
    p.uA(r) = hi - Bq(6 + j);
  }
  // Contact rows (eq. 25), each wheel's pyramid with the margin and its slip scale.
  int active = 0;
  for (int c = 0; c < num_contacts_; ++c) {
    const int r = contact_row(c);
    const double mu = EffectiveFriction(c) / std::sqrt(2.0);
    if (!in_contact[static_cast<std::size_t>(c)]) {
      p.A.middleRows(r, kRowsPerContact).setZero();
      p.lA.segment(r, kRowsPerContact).setConstant(-kInf);
      p.uA.segment(r, kRowsPerContact).setConstant(kInf);
      continue;
    }
    const auto Ac = contacts.Ac_T().middleRows(3 * active, 3);
    const auto Bc = contacts.Bc().segment(3 * active, 3);
    ++active;
    const Eigen::Matrix3d& R = R_WC[static_cast<std::size_t>(c)];
    const Eigen::Vector3d t = R.col(0), b = R.col(1), u = R.col(2);
    const Eigen::Vector3d normals[4] = {t - mu * u, t + mu * u, b - mu * u, b + mu * u};
    for (int k = 0; k < 4; ++k) {
      p.A.row(r + k).noalias() = normals[k].transpose() * Ac;
      const double offset = normals[k].dot(Bc);
      // (t - mu' u)'F <= 0 for k even, (t + mu' u)'F >= 0 for k odd.
      p.lA(r + k) = (k % 2 == 0) ? -kInf : -offset;
      p.uA(r + k) = (k % 2 == 0) ? -offset : kInf;
    }
    p.A.row(r + 4).noalias() = u.transpose() * Ac;
    p.lA(r + 4) = settings_.normal_force_min_n - u.dot(Bc);
    p.uA(r + 4) = settings_.normal_force_max_n - u.dot(Bc);
  }
  p.lb = -settings_.tau_max;
  p.ub = settings_.tau_max;
}

}  // namespace wbc
