#pragma once
// The terrain under each wheel, estimated from the kinematics (docs/controller.md, "Terrain under
// the wheels"): the contact normal of eq. (6)-(8) and the extra wheel angle that rolling over
// the terrain takes beyond the flat-ground reference of the wheel task (eq. 27).
//
// Normal. A wheel of radius r touching a rigid, static surface keeps its centre C at distance r
// from it along the contact normal n, so the centre's velocity is tangent to the surface:
// v_C . n = 0, whatever the legs do and with or without slip. n also lies in the wheel plane
// (it passes through the centre), so n = +-(a x v_p) / |v_p| with a the spin axis and v_p the
// centre velocity in the wheel plane, the sign taken upwards. This needs no terrain description
// and no contact force sensor; it is what the kinematics give at 1 kHz. It is updated only while
// the wheel is in contact and its centre moves faster than kMinSpeed (below, the direction of
// v_p is noise), low-pass filtered over kFilterS (velocity noise, the jitter of the simulated
// chords) and bounded to kMaxTilt from the prior normal (ControllerState::ground_normal_W): a
// wrong estimate cannot turn the friction pyramid of eq. (24) on its side.
//
// Wheel angle. Rolling without slip, the wheel turns (v_C . t) / r with t = a x n the rolling
// direction; the flat-ground reference assumes t0 = a x n0 (n0 the prior). The offset
//   d(offset)/dt = v_C . (t - t0) / r          [rad/s], integrated while in contact,
// is the angle the wheel must turn beyond the planner's reference to roll the arc length of the
// terrain instead of its horizontal projection (about 0.1 rad over a 4 cm bump). It is 0 on the
// prior's plane. The wheel task tracks reference + offset.
//
// Update is noexcept and allocates nothing.

#include <Eigen/Core>
#include <array>

#include "common/robot_layout.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbc {

class WheelTerrain {
 public:
  static constexpr int kWheels = wbcd::common::kNumWheels;
  /// The centre speed in the wheel plane below which the normal is not updated [m/s].
  static constexpr double kMinSpeed = 0.05;
  /// Time constant of the normal's low-pass filter [s]: a 0.4 m bump at 1 m/s takes 0.4 s.
  /// Measured on the door mission's 5 cm step (with the tilt bound at 1.1 rad): 3 ms follows the
  /// wheel's bounce off the edge (0.114 rad of wheel RMS), 20 ms lags the edge (0.028), 10 ms
  /// 0.022; on the wall mission 20 ms gave 0.0046 against 0.0016.
  static constexpr double kFilterS = 0.01;
  /// Largest angle between the estimate and the prior normal [rad]: above the simulator's
  /// steepest slope (0.5 rad, docs/simulation.md, "Terrain"). A wheel against the edge of a 5 cm
  /// step has its normal at 1.05 rad from z, but admitting it is what breaks: on the 5 cm step
  /// with 0.8 or 1.1 the bouncing wheel's estimate swings and the wall mission falls (0.8: the
  /// door mission too); with 0.6 both finish (docs/controller.md, "Terrain under the wheels").
  static constexpr double kMaxTilt = 0.6;

  /// Forgets the estimates: the offsets to 0 now (a caller that builds a reference from them
  /// sees the reset at once), the normals back to the prior at the next Update.
  void Reset() noexcept {
    initialized_ = false;
    offset_.setZero();
    rate_.setZero();
  }

  /// One tick: `ws` holds the placements and velocities of (q, v); `prior_W` is the state's unit
  /// ground normal; dt the control period [s].
  void Update(const Model& model, const Workspace& ws, const std::array<int, kWheels>& wheel_bodies,
              const std::array<bool, kWheels>& in_contact, const Eigen::Vector3d& prior_W,
              double radius_m, double dt_s) noexcept;

  /// Estimated unit contact normal of wheel k, world.
  const Eigen::Vector3d& normal(int k) const { return normal_[static_cast<std::size_t>(k)]; }
  /// The wheel angles beyond the flat-ground reference [rad] and their rates [rad/s].
  const Eigen::Vector4d& angle_offset() const { return offset_; }
  const Eigen::Vector4d& rate_offset() const { return rate_; }

 private:
  std::array<Eigen::Vector3d, kWheels> normal_{};
  Eigen::Vector4d offset_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d rate_ = Eigen::Vector4d::Zero();
  bool initialized_ = false;
};

}  // namespace wbc
