#pragma once
// The inequality constraints of eq. (24)-(25) on the actuated torques tau, written into a fixed
// layout of QP rows (sizes fixed at configure; a wheel out of contact keeps its rows, with
// infinite bounds):
//
//   rows [0, P)            joint position over the horizon dt (joints with position limits):
//                          q_min <= q + qd dt + 1/2 qdd dt^2 <= q_max,  qdd = Aq' tau + Bq
//   rows [P, P + na)       joint velocity: -qd_max <= qd + qdd dt <= qd_max
//   rows per wheel c, 5:   friction pyramid with mu' = mu (1 - margin) s_c / sqrt(2) (eq. 25;
//                          margin the friction margin, s_c the wheel's slip scale, 1 unless it
//                          slips: docs/controller.md, "Margins"), 4 one-sided rows
//                          (t - mu' u)'Fc <= 0, (t + mu' u)'Fc >= 0, same with b,
//                          and the normal force band fz_min <= u'Fc <= fz_max [N]
//   bounds                 -tau_max <= tau <= tau_max
// with Fc = Ac' tau + Bc of the contact elimination, (t, b, u) the contact frame of each wheel in
// world (tangent along the rolling direction, lateral, normal).
// If a joint is already beyond a limit, its row is relaxed to "do not move further out" so that
// the QP stays feasible and brings it back.

#include <Eigen/Core>
#include <array>

#include "wbc/controller/contact_elimination.h"
#include "wbc/qp/qp_problem.h"

namespace wbc {

struct ConstraintSettings {
  double horizon_s = 0.001;  ///< dt of the position and velocity rows [s]
  double friction_mu = 0.6;  ///< friction coefficient (-)
  /// The pyramid is built at friction_mu * (1 - friction_margin) [-], in [0, 1).
  double friction_margin = 0.0;
  double normal_force_min_n = 10.0;
  double normal_force_max_n = 1500.0;
  Eigen::VectorXd q_lower;  ///< na, -inf for continuous joints [rad]
  Eigen::VectorXd q_upper;  ///< na, +inf for continuous joints [rad]
  Eigen::VectorXd qd_max;   ///< na [rad/s]
  Eigen::VectorXd tau_max;  ///< na [N m]
  /// The position rows ask for at most the deceleration this fraction of a joint's torque
  /// limit gives it alone (its diagonal entry of qdd = Aq' tau) [-]; infinity: the exact rows.
  double brake_torque_fraction = 0.5;
};

class QpConstraints {
 public:
  static constexpr int kMaxContacts = 4;
  static constexpr int kRowsPerContact = 5;

  /// \param num_contacts wheels that may touch the ground (rows are kept for each)
  QpConstraints(const ConstraintSettings& settings, int num_contacts);

  /// Rows of the QP: position-limited joints + na + 5 per contact; variables na; no equality.
  qp::QpDimensions dims() const;

  /// Fills A, lA, uA, lb, ub of `problem` (sized with dims()). No allocation.
  /// \param q_joints, qd_joints the actuated joints' positions [rad] and rates [rad/s]
  /// \param in_contact which wheels are in contact; the active ones are the rows of Jc, in order
  /// \param R_WC       each wheel's contact frame in world (columns t, b, u)
  void Fill(const Eigen::Ref<const Eigen::VectorXd>& q_joints,
            const Eigen::Ref<const Eigen::VectorXd>& qd_joints, const ContactElimination& contacts,
            const std::array<bool, kMaxContacts>& in_contact,
            const std::array<Eigen::Matrix3d, kMaxContacts>& R_WC,
            qp::QpProblem* problem) const noexcept;

  /// Wheel `contact`'s pyramid at `scale` (in (0, 1]) times the others' from the next Fill on
  /// (the slip reaction, wheel_slip.h). noexcept, no allocation.
  void SetFrictionScale(int contact, double scale) noexcept {
    friction_scale_[static_cast<std::size_t>(contact)] = scale;
  }
  /// The coefficient wheel `contact`'s pyramid is built with: mu (1 - margin) scale [-].
  double EffectiveFriction(int contact) const noexcept {
    return settings_.friction_mu * (1.0 - settings_.friction_margin) *
           friction_scale_[static_cast<std::size_t>(contact)];
  }

  int position_rows() const { return static_cast<int>(limited_joints_.size()); }
  int velocity_row(int joint) const { return position_rows() + joint; }
  int contact_row(int contact) const { return position_rows() + na_ + kRowsPerContact * contact; }

 private:
  ConstraintSettings settings_;
  int na_;
  int num_contacts_;
  std::vector<int> limited_joints_;
  std::array<double, kMaxContacts> friction_scale_ = {1.0, 1.0, 1.0, 1.0};
};

}  // namespace wbc
