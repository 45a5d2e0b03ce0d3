#pragma once
// reference_t (LCM, lcmtypes/reference_t.lcm) <-> wbc::ControllerReference. Shared by the
// daemon (LCM thread: message -> controller) and wbcd-planner (mission -> message). Same frames
// and units on both sides; quaternions x y z w. Allocation-free for sized references.

#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <wbcd/reference_t.hpp>
#include <wbcd/robot_state_t.hpp>

#include "wbc/controller/controller_io.h"
#include "wbc/model.h"

namespace wbcd {

/// Wheel modes per wheel, LF RF LH RH: reference_t::WHEEL_HOLD or WHEEL_DRIVE.
using WheelModes = std::array<std::int8_t, 4>;

/// Index of arm_1 in the joint (posture) vector, the messages' (the RT loop checks the model
/// against it at start-up).
inline constexpr int kArmOffset = robot_state_t::ARM_OFFSET;

/// Fills `ref` (posture sized na) from `msg`. The posture is `nominal_posture` with the arm's
/// entries from the message if it says use_arm_posture. The hand's force row is the message's;
/// an unknown hand_force_mode (the validator rejects it first) is the row off.
void FromLcm(const reference_t& msg, const Eigen::VectorXd& nominal_posture,
             wbc::ControllerReference* ref, WheelModes* wheel_modes) noexcept;

/// Fills every field of `msg` except utime, seq and validity_us from `ref`; use_arm_posture is
/// true and the arm's posture entries are copied.
void ToLcm(const wbc::ControllerReference& ref, const WheelModes& wheel_modes,
           reference_t* msg) noexcept;

/// The configuration q (nq, wbc/model.h: p_WB, quaternion x y z w, the joints in the messages'
/// order, which the daemon checks is the model's) of a robot_state_t: the one conversion the
/// planner (its mission's start) and wbcd-log (the ticks it rebuilds) share. `q` sized nq.
/// Inline: wbcd-log uses it without linking the daemon.
inline void ConfigurationFromLcm(const robot_state_t& state, Eigen::VectorXd* q) noexcept {
  for (int k = 0; k < 3; ++k) (*q)(k) = state.p_WB[k];
  for (int k = 0; k < 4; ++k) (*q)(3 + k) = state.quat_WB_xyzw[k];
  for (int i = 0; i < robot_state_t::NUM_JOINTS; ++i) (*q)(wbc::kBaseNq + i) = state.q[i];
}

}  // namespace wbcd
