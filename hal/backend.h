#pragma once
// hal::Backend: the one interface between the daemon's tick and a robot, real (CAN, hal/) or
// simulated (Bullet, sim_backend/). The daemon does not know which one it has
// (docs/architecture.md, "Code conventions"; docs/simulation.md, "hal::Backend"). hal knows
// nothing of the controller: the I/O types below are plain measurements and torques in the
// model's joint order (config robot.joints: legs LF RF LH RH by HAA HFE KFE, wheels LF RF LH RH,
// arm 1..6).
//
// Lifecycle (the base class enforces the transitions; a backend implements the On* hooks):
//
//   state         | entered by                 | actuators                         | Read | Write
//   --------------+----------------------------+-----------------------------------+------+------
//   UNCONFIGURED  | construction               | unpowered; hydraulic valves       | no   | no
//                 |                            | closed, wheel holding brakes on   |      |
//   INACTIVE      | Configure(), Deactivate()  | drives powered but disabled,      | yes  | no
//                 |                            | brakes on (joints held by the     |      |
//                 |                            | valves, wheels by their brakes);  |      |
//                 |                            | sensors live                      |      |
//   ACTIVE        | Activate()                 | drives enabled in torque mode,    | yes  | yes
//                 |                            | brakes released: Write's torque   |      |
//                 |                            | is what the joints get            |      |
//
// Transitions: Configure UNCONFIGURED -> INACTIVE (opens buses, builds the world, sizes
// everything; throws std::runtime_error-derived errors with a message); Activate INACTIVE ->
// ACTIVE; Deactivate ACTIVE -> INACTIVE (brakes on, the torque command is dropped). A transition
// asked from the wrong state throws std::logic_error and changes nothing. These are configure-time
// calls, made off the tick.
//
// Read and Write are the tick path: noexcept, no allocation, no exceptions; they return an
// IoStatus. Called in a state where they are not allowed (table above) they do nothing and return
// kNotAllowed. Times are microseconds: of CLOCK_MONOTONIC on the robot, of simulated time in the
// simulator (a lockstep simulator advances one control period per Write).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/robot_layout.h"
#include "hal/health.h"

namespace hal {

/// Time stamp [us]: CLOCK_MONOTONIC on hardware, simulated time in simulation.
using TimeUs = std::int64_t;

using wbcd::common::kNumWheels;  // LF RF LH RH (common/robot_layout.h)

enum class LifecycleState : std::uint8_t { kUnconfigured, kInactive, kActive };

const char* ToString(LifecycleState state);

/// Outcome of one Read or Write.
enum class IoStatus : std::uint8_t {
  kOk = 0,
  kNotAllowed,    ///< not allowed in the current lifecycle state; nothing was read or written
  kSizeMismatch,  ///< a vector is not sized for num_joints(); nothing was read or written
  kInvalidValue,  ///< a NaN or infinite command; nothing was written (the last torque holds)
  kError,         ///< the backend failed (bus error, simulation diverged): deactivate
};

const char* ToString(IoStatus status);

/// One reading of every sensor. Vectors are sized by Backend::MakeState.
struct State {
  TimeUs stamp_us = 0;  ///< when the measurements were taken [us]
  // Joint encoders and torque sensors, model joint order (na) [rad, rad/s, N m].
  Eigen::VectorXd joint_position;
  Eigen::VectorXd joint_velocity;
  Eigen::VectorXd joint_torque;  ///< measured (actuator output) torque
  // IMU on the base, its axes those of the base frame B.
  Eigen::Quaterniond imu_orientation_WB = Eigen::Quaterniond::Identity();  ///< R_WB
  Eigen::Vector3d imu_angular_velocity_B = Eigen::Vector3d::Zero();        ///< w_WB in B [rad/s]
  // GPS-like base position and velocity of the base frame origin Bo, world frame W (z up).
  Eigen::Vector3d base_position_W = Eigen::Vector3d::Zero();  ///< p_WBo [m]
  Eigen::Vector3d base_velocity_W = Eigen::Vector3d::Zero();  ///< v_WBo in W [m/s]
  /// Whether each wheel LF RF LH RH touches the ground (valid only if wheel_contact_known).
  std::array<bool, kNumWheels> wheel_contact = {false, false, false, false};
  bool wheel_contact_known = false;  ///< false when the backend cannot sense contacts
};

/// What the tick asks the actuators for. Sized by Backend::MakeCommand.
struct Command {
  Eigen::VectorXd joint_torque;  ///< desired torque, model joint order (na) [N m]
};

class Backend {
 public:
  virtual ~Backend() = default;
  Backend(const Backend&) = delete;
  Backend& operator=(const Backend&) = delete;

  /// UNCONFIGURED -> INACTIVE. Throws std::logic_error from another state; the backend's own
  /// errors (std::runtime_error or derived) leave it UNCONFIGURED.
  void Configure();
  /// INACTIVE -> ACTIVE. Throws std::logic_error from another state.
  void Activate();
  /// ACTIVE -> INACTIVE. Throws std::logic_error from another state.
  void Deactivate();

  /// Fills `state` (made by MakeState) with the latest measurements. Allowed INACTIVE and ACTIVE.
  IoStatus Read(TimeUs time_us, State* state) noexcept;
  /// Sends `command` (made by MakeCommand). Allowed ACTIVE only.
  IoStatus Write(TimeUs time_us, const Command& command) noexcept;
  /// A tick without torque (the daemon's STANDBY, FAULT, ESTOP): the actuators get no torque,
  /// and a bus backend keeps its cycle alive (SYNC, heartbeat, drives held torque-free).
  /// Allowed INACTIVE and ACTIVE; the simulator does nothing (it advances only on Write).
  IoStatus Idle(TimeUs time_us) noexcept;

  /// The first device or bus fault seen by the last Read (kNone when all is well). Read's status
  /// says whether the measurements are usable; this says whether the actuators are.
  virtual FaultReport fault() const noexcept { return {}; }
  /// Fills `report` with the devices and buses (as device_names() and bus_names() order them).
  virtual void ReadHealth(HealthReport* report) const noexcept { report->num_devices = 0; }
  /// The daemon's CLEAR_FAULT: ask the devices in FAULT for a fault reset (a bus backend sends
  /// the reset on its next cycles; the simulator has nothing to reset). Tick-side, noexcept.
  virtual void RequestFaultReset() noexcept {}
  /// The devices and buses of ReadHealth, for hal_status_t and fault messages.
  virtual std::vector<std::string> device_names() const { return {}; }
  virtual std::vector<std::string> bus_names() const { return {}; }

  LifecycleState lifecycle_state() const { return state_; }
  /// Number of actuated joints (na), valid after construction.
  virtual int num_joints() const = 0;

  /// A State and a Command sized for this backend (allocate here, not in the tick).
  State MakeState() const;
  Command MakeCommand() const;

 protected:
  Backend() = default;

  virtual void OnConfigure() = 0;
  virtual void OnActivate() = 0;
  virtual void OnDeactivate() = 0;
  /// Called only when allowed and with correctly sized arguments.
  virtual IoStatus OnRead(TimeUs time_us, State* state) noexcept = 0;
  virtual IoStatus OnWrite(TimeUs time_us, const Command& command) noexcept = 0;
  virtual IoStatus OnIdle(TimeUs /*time_us*/) noexcept { return IoStatus::kOk; }

 private:
  LifecycleState state_ = LifecycleState::kUnconfigured;
};

}  // namespace hal
