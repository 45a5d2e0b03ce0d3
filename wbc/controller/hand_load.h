#pragma once
// The hand's unknown load (docs/controller.md, "The hand's unknown load"): a constant wrench on
// the hand that the model does not know (a payload, a tool, the arm's own model error),
// integrated from the end-effector task's pose error and told to the dynamics as a known
// external wrench, as the hand's measured contact force is (hand_force.h):
//
//   F_hat <- F_hat - kF e_p dt,        |F_hat| <= F_max   [N]   world axes, at E's origin
//   M_E   <- M_E - kM R_WE' e_R dt,    |M_E| <= M_max     [N m] E's axes, about E's origin
//
// each learning only while its error is within its band (|e_p| <= learn_max_error_m, |e_R| <=
// learn_max_rotation_rad), from the error beyond a dead band, and while the hand is free; the
// moment in the hand's axes (a load fixed in the hand turns with it), the force in the world's (a
// weight does not).
//
// e_p = p_WE^d - p_WE [m] and e_R = log(R_WE^d R_WE') [rad, world], the task's own errors
// (eq. 29). A load that pulls the hand off its reference makes the error, the error grows the
// estimate until the dynamics carry the load (h - J_E' [M_hat; F_hat], eq. 28's known
// generalized forces, with M_hat = R_WE M_E) and the error is down to the dead band.
//
// Why a wrench and not an integral term in the task's acceleration: eq. (29)'s impedance acts
// on accelerations, so its stiffness against a force is Lambda kp, Lambda the hand's
// operational-space inertia, small about the wrist's light distal links (0.04 kg at the hand
// turns it 0.06 rad), and an integral in acceleration would need an authority that scales with
// 1 / Lambda. As a wrench its bound is a load (what the arm is rated to carry), whatever the
// posture.
// Stability, one direction: Lambda s^3 + Lambda kd s^2 + Lambda kp s + k has its roots in the
// left half plane for k < Lambda kp kd.

#include <Eigen/Core>

#include "wbc/controller/controller_params.h"

namespace wbc {

/// Pose errors below these are the tracking's own, not a load [m, rad]: a moving reference's lag
/// (0.2 mm at 1 m/s in the drive), integrated over the wall's 8 s drive, turned its hand 0.025
/// rad RMS over the wash (0.0009 without the estimate).
inline constexpr double kLoadDeadBandM = 0.002;
inline constexpr double kLoadDeadBandRad = 0.01;
/// The estimate learns only while the hand's reference accelerates less than these [m/s^2,
/// rad/s^2]: a constant load shows in the error of a slow reference (hand_force.cc).
inline constexpr double kLoadLearnMaxAccel = 1.0;
inline constexpr double kLoadLearnMaxAngularAccel = 2.0;
/// Nor while the hand's velocity is further than these from its reference's [m/s, rad/s]: a load
/// makes a steady error, a transient does not (a 5 cm step's impact flung the wall's hand 25 cm,
/// and learned as a load it turned the hand 0.083 rad RMS over the wash that followed; 0.014
/// with this gate). Tighter gates (0.05 m/s, 0.3 rad/s) kept the door from ever learning 0.5 kg.
inline constexpr double kLoadLearnMaxSpeedError = 0.2;
inline constexpr double kLoadLearnMaxRateError = 1.0;

class HandLoadEstimate {
 public:
  HandLoadEstimate(const HandLoadParams& params, double dt) : p_(params), dt_(dt) {}

  /// Off when both gains are 0: the estimate stays zero.
  bool enabled() const noexcept { return p_.force_gain > 0.0 || p_.moment_gain > 0.0; }
  void Reset() noexcept {
    force_.setZero();
    moment_.setZero();
    moment_E_.setZero();
  }

  /// Once per tick. `R_WE` the hand's orientation; `e_rot` [rad] and `e_pos` [m] the task's
  /// errors (world axes); `frozen_axis` a unit axis along which the force estimate does not learn
  /// (the force row's, whose position error along it is the contact's, not a load), or zero;
  /// `learn` false holds the estimate (the moment turns with the hand). No allocation.
  void Update(const Eigen::Matrix3d& R_WE, const Eigen::Vector3d& e_rot,
              const Eigen::Vector3d& e_pos, const Eigen::Vector3d& frozen_axis,
              bool learn) noexcept {
    // Beyond the learning bands the error is a reference the hand has not reached (or cannot),
    // not a load: integrating it would wind the estimate up into a push toward it. Within the
    // dead band it is the tracking's own (a moving reference's lag), not a load either.
    if (learn && e_pos.norm() <= p_.learn_max_error_m) {
      const Eigen::Vector3d e = e_pos - frozen_axis * frozen_axis.dot(e_pos);
      force_ = Clamped(force_ - p_.force_gain * dt_ * Deadband(e, kLoadDeadBandM), p_.max_force_n);
    }
    if (learn && e_rot.norm() <= p_.learn_max_rotation_rad) {
      moment_E_ = Clamped(
          moment_E_ - p_.moment_gain * dt_ * (R_WE.transpose() * Deadband(e_rot, kLoadDeadBandRad)),
          p_.max_moment_nm);
    }
    moment_ = R_WE * moment_E_;
  }

  /// The environment's (the load's) force on the hand at E's origin [N] and its moment about
  /// it [N m], world axes.
  const Eigen::Vector3d& force() const noexcept { return force_; }
  const Eigen::Vector3d& moment() const noexcept { return moment_; }

 private:
  static Eigen::Vector3d Deadband(const Eigen::Vector3d& x, double band) noexcept {
    const double norm = x.norm();
    return norm > band ? Eigen::Vector3d(x * (1.0 - band / norm)) : Eigen::Vector3d::Zero();
  }
  static Eigen::Vector3d Clamped(const Eigen::Vector3d& x, double bound) noexcept {
    const double norm = x.norm();
    return norm > bound ? Eigen::Vector3d(x * (bound / norm)) : x;
  }

  HandLoadParams p_;
  double dt_;
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_E_ = Eigen::Vector3d::Zero();  // the moment in E's axes
};

}  // namespace wbc
