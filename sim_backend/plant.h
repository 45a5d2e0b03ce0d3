#pragma once
// The simulated robot where it differs from the controller's nominal model (docs/simulation.md,
// "The plant"): a payload at the hand, base mass and centre-of-mass errors, joint limits, and
// external wrench pulses on the base. All of it acts on the Bullet multibody only; the controller
// keeps its wbc::Model. Frames: E is the end-effector frame (SimWorldParams::ee_frame), B the base
// body frame (wbc's, the URDF's base_link), W the world frame; SI units.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "wbc/model.h"
#include "wbc/spatial/spatial_inertia.h"

namespace wbcd::sim {

/// Inertial errors of the plant against the model it was built from.
struct PlantMismatch {
  /// A point mass rigidly held by the hand [kg], >= 0 (0: none), at `payload_offset_E_m` in the
  /// end-effector frame E (SimWorldParams::ee_frame) [m].
  double payload_mass_kg = 0.0;
  Eigen::Vector3d payload_offset_E_m = Eigen::Vector3d::Zero();
  /// The base body's mass is the URDF's times this [-], > 0; its rotational inertia is scaled
  /// alike (the same shape, denser), so a scale of 1 is the URDF's base.
  double base_mass_scale = 1.0;
  /// Added to the base body's centre of mass, base frame B [m].
  Eigen::Vector3d base_com_offset_B_m = Eigen::Vector3d::Zero();
};

/// A wrench on the base during [time_s, time_s + duration_s) of simulated time: `force_W_n` [N]
/// (world frame) acting at `point_B_m` (base frame B, from the base origin [m]), plus a pure
/// torque `torque_W_nm` [N m] (world frame). Applied on every step whose middle lies in the
/// window: a window on the tick grid gets exactly duration_s / dt steps.
struct WrenchPulse {
  double time_s = 0.0;      ///< start [s], >= 0
  double duration_s = 0.1;  ///< [s], > 0
  Eigen::Vector3d force_W_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_W_nm = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_B_m = Eigen::Vector3d::Zero();
};

/// Throws wbc::ConfigError naming the field ("sim world: plant.base_mass_scale must be ...").
void Validate(const PlantMismatch& p);
void Validate(const WrenchPulse& p, const std::string& what);

/// Every body's inertia (body order, body frames) of the plant: the model's, with the base's
/// mass scaled and its CoM moved, and the payload lumped into the body carrying `ee_frame`.
/// Throws wbc::ConfigError when there is a payload and `ee_frame` is not a frame of the model.
std::vector<wbc::SpatialInertia> PlantInertias(const wbc::Model& model, const PlantMismatch& p,
                                               const std::string& ee_frame);

}  // namespace wbcd::sim
