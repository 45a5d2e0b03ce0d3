#pragma once
// Slip of each wheel, detected from the kinematics (docs/controller.md, "Margins"): the velocity
// of the wheel's contact point P = C - r n (C the centre, n the terrain normal of WheelTerrain)
//
//   v_P = v_C + w_W x (-r n)          [m/s, world]
//
// is zero for a wheel that rolls without slip, whatever the legs do. Its component along the
// rolling direction t is r times the difference between the wheel's measured rate and the rate it
// would have rolling at its hub's measured velocity (v_C . t / r, the rate the reference governor
// keeps the drive reference near); its lateral component is the wheel sliding sideways. Both are
// what the friction pyramid of eq. (24) is there to prevent, so the slip speed is the norm of v_P
// in the ground plane.
//
// A wheel is slipping after its slip speed stayed above `on_speed_m_s` for `confirm_ticks`
// consecutive ticks in contact, and stops slipping after it stayed below `off_speed_m_s` for
// `release_ticks` (hysteresis in the level and in time: one noisy sample neither raises nor
// clears the flag). A wheel out of contact is not slipping (its flag and counts reset).
// Update is noexcept and allocates nothing.

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "common/robot_layout.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbc {

/// controller.slip of config/wbcd.yaml (docs/configuration.md).
struct SlipDetectionParams {
  double on_speed_m_s = 0.05;   ///< slip speed that raises the flag [m/s]
  double off_speed_m_s = 0.02;  ///< slip speed below which it clears [m/s] (<= on_speed_m_s)
  int confirm_ticks = 5;        ///< consecutive ticks above on_speed_m_s to raise [-]
  int release_ticks = 50;       ///< consecutive ticks below off_speed_m_s to clear [-]
  /// The reaction: a slipping wheel's friction pyramid at this fraction of the others' [-]
  /// (1: detection only). docs/controller.md, "Margins", says why this reaction.
  double friction_scale = 0.5;
};

class WheelSlip {
 public:
  static constexpr int kWheels = wbcd::common::kNumWheels;

  explicit WheelSlip(const SlipDetectionParams& params = {}) : p_(params) {}

  /// Clears the flags and the debounce counts (not the totals).
  void Reset() noexcept;

  /// One tick: `ws` holds the placements and velocities of (q, v); `normal_W` each wheel's unit
  /// contact normal (world), `in_contact` which wheels touch.
  void Update(const Model& model, const Workspace& ws, const std::array<int, kWheels>& wheel_bodies,
              const std::array<bool, kWheels>& in_contact,
              const std::array<Eigen::Vector3d, kWheels>& normal_W, double radius_m) noexcept;

  const SlipDetectionParams& params() const noexcept { return p_; }
  /// Wheel k's slip speed of the last Update: |v_P| in the ground plane [m/s] (0 out of contact).
  double slip_speed(int k) const noexcept { return speed_[static_cast<std::size_t>(k)]; }
  /// Its component along the rolling direction [m/s]: r (measured rate - rolling rate).
  double slip_longitudinal(int k) const noexcept {
    return longitudinal_[static_cast<std::size_t>(k)];
  }
  bool slipping(int k) const noexcept { return slipping_[static_cast<std::size_t>(k)]; }
  /// Ticks wheel k was flagged slipping, and times the flag was raised, since construction [-].
  std::int64_t slip_ticks(int k) const noexcept { return ticks_[static_cast<std::size_t>(k)]; }
  std::int64_t slip_onsets(int k) const noexcept { return onsets_[static_cast<std::size_t>(k)]; }
  /// The friction pyramid scale of wheel k this tick: friction_scale while slipping, else 1.
  double friction_scale(int k) const noexcept { return slipping(k) ? p_.friction_scale : 1.0; }

 private:
  SlipDetectionParams p_;
  std::array<double, kWheels> speed_{};
  std::array<double, kWheels> longitudinal_{};
  std::array<bool, kWheels> slipping_{};
  std::array<int, kWheels> above_{};  // consecutive ticks above on_speed_m_s
  std::array<int, kWheels> below_{};  // consecutive ticks below off_speed_m_s
  std::array<std::int64_t, kWheels> ticks_{};
  std::array<std::int64_t, kWheels> onsets_{};
};

}  // namespace wbc
