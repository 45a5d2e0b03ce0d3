#pragma once
// Force-regulated hand contact (docs/controller.md, "Force-regulated hand contact"): hybrid
// position-force control of the end-effector task's linear rows along one world axis n, the
// direction the hand pushes (the contact's inward normal), with the contact force fed forward
// into the dynamics as a known generalized force.
//
//   rows off n     the task's Cartesian impedance, unchanged (eq. 29)
//   row along n    kRegulate: a_n = kf (f_d - f_m) + ki int (f_d - f_m) dt - kv (n . v_E)
//                  kLimit:    a_n = s n . a_pd for a push (n . a_pd > 0), s = clamp((f_max -
//                             f_m) / (0.2 f_max), 0, 1), and beyond the bound (f_m > f_max) at
//                             most kf (f_max - f_m): the impedance, faded out near the bound
//   dynamics       h - J_C' F_ff (eq. 28's known generalized forces), F_ff the environment's
//                  force on the hand: the filtered measurement, or -f_d n without one; J_C the
//                  point Jacobian of the contact point C = E + rho n (rho: contact_offset_m)
//
// f_m = -n . F_W is the push the environment resists with [N] (F_W its force on the hand, world
// axes, at the end-effector frame's origin), a_pd the impedance's linear demand [m/s^2], v_E the
// frame's velocity (world) [m/s]. With F_ff = the measured force, a rigid contact turns the
// normal row's unmet a_n into Lambda_n a_n more force per tick, so the row integrates the force
// error (stable for 0 < Lambda_n kf < 2, Lambda_n the hand's inertia along n [kg]) and the
// orientation rows see only what the model does not predict: the change of the force, not the
// force.
//
// The hand's unknown load (hand_load.h) enters the same generalized force, in every mode: the
// dynamics are told the measured contact and the estimated load alike.

#include <array>

#include <Eigen/Core>

#include "wbc/controller/controller_io.h"
#include "wbc/controller/controller_params.h"
#include "wbc/controller/fixed_size.h"
#include "wbc/controller/hand_load.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbc {

/// kRegulate integrates the force error only with at least this push measured (in contact) [N].
inline constexpr double kContactPushN = 0.5;
/// kLimit: the push fades out over this fraction of the bound below it.
inline constexpr double kLimitMarginFraction = 0.2;

class HandForce {
 public:
  using VectorN = BoundedVector<kMaxDof>;

  /// `frame`: the end-effector frame (Model::frames() index); dt the control period [s].
  HandForce(const Model& model, int frame, const HandForceParams& params,
            const HandLoadParams& load, double dt);

  /// Forgets the measurement filter, the force row's integral and the load estimate.
  void Reset() noexcept;

  /// Once per tick after the kinematics of `state` (ws current). No allocation.
  void Update(const Model& model, const Workspace& ws, const ControllerState& state,
              const ControllerReference& reference) noexcept;

  bool active() const noexcept { return mode_ != HandForceMode::kNone; }
  /// The end-effector task's linear demand (world, m/s^2) with its component along n replaced by
  /// the force row's a_n; unchanged when not active.
  Eigen::Vector3d ShapeLinearDemand(const Eigen::Vector3d& a_pd) const noexcept;
  /// J_C' F_ff + J_E' [M_hat; F_hat] (nv) [N, N m]: the controller subtracts it from h. Zero
  /// when the row is not active and the load estimate is off.
  const VectorN& generalized_force() const noexcept { return tau_ext_; }
  /// The filtered push f_m along n [N] (0 without a measurement or when not active).
  double measured_push_n() const noexcept { return f_m_; }
  /// The force row's a_n of the last Update [m/s^2] (before ShapeLinearDemand's kLimit min).
  double normal_accel() const noexcept { return a_n_; }
  const Eigen::Vector3d& axis() const noexcept { return n_; }
  const HandLoadEstimate& load() const noexcept { return load_; }

 private:
  /// The force row's part of Update: a_n and the fed-forward contact force (mode not kNone).
  void UpdateRow(const ControllerState& state, const ControllerReference& reference) noexcept;
  /// The hand's velocity within kLoadLearnMaxSpeedError / kLoadLearnMaxRateError of its
  /// reference's: its error is steady, as a constant load's is.
  bool Settled(const ControllerState& state, const ControllerReference& reference) const noexcept;
  /// A joint of the hand's chain within learn_min_limit_distance_rad of a position limit.
  bool NearJointLimit(const Eigen::VectorXd& q) const noexcept;

  /// The hand's chain's limited joints: q index, lower, upper [rad].
  struct ChainJoint {
    int q_index = 0;
    double lower = 0.0;
    double upper = 0.0;
  };
  static constexpr int kMaxChainJoints = 16;
  std::array<ChainJoint, kMaxChainJoints> chain_{};
  int num_chain_ = 0;
  double limit_distance_ = 0.0;

  HandForceParams p_;
  int body_ = 0;
  RigidTransform X_BF_;
  double alpha_ = 1.0;  // low-pass coefficient of the measurement, dt / (filter_time_s + dt)
  Matrix6Xd J6_;
  VectorN tau_ext_;
  Eigen::Vector3d F_filt_ = Eigen::Vector3d::Zero();
  bool have_filter_ = false;
  HandForceMode mode_ = HandForceMode::kNone;
  Eigen::Vector3d n_ = Eigen::Vector3d::Zero();
  double f_m_ = 0.0;
  double a_n_ = 0.0;
  double f_cmd_ = 0.0;
  double kv_term_ = 0.0;   // kv (n . v_E)
  double integral_ = 0.0;  // ki times the integral of the force error [m/s^2]
  double dt_ = 0.001;
  HandLoadEstimate load_;
};

}  // namespace wbc
