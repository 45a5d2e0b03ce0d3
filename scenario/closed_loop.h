#pragma once
// ClosedLoop: wbc::Controller driving SimBackend in lockstep, one control period per Step, with
// the references of a planner::Mission (the drive, door or wall; docs/planner.md). Ideal state
// estimation: the controller state is read straight from the sensors (hal::State); with sensor
// noise or latency configured in the backend the controller sees them, the latency compensated by
// the controller configuration's measurement_latency_s (estimation/state_prediction.h) as in the
// daemon. The mission is sampled every tick, or every planner_period_s as a planner process
// slower than the tick would be, each tick's reference then the last sample carried forward by
// its age (wbc/controller/reference_extrapolation.h) as in the daemon (docs/simulation.md,
// "Planner period").
//
// What ClosedLoop adds to the mission is only what needs the simulator: the initial state it
// starts the mission from, and the truth it records for the logs (TickRecord).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>

#include "planner/end_effector_plan.h"
#include "planner/mission.h"
#include "sim_backend/sim_backend.h"
#include "wbc/controller/controller.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbcd::sim {

/// Builds the arm's plan from the planned path and the initial end-effector pose relative to the
/// initial base position (the HoldPlan when empty).
using ArmPlanFactory = std::function<std::unique_ptr<planner::EndEffectorPlan>(
    const planner::Path& path, const planner::Pose& ee0_rel)>;

struct ClosedLoopSetup {
  wbc::ControllerSetup controller;
  Eigen::VectorXd nominal_posture;  ///< posture reference (na) [rad]
  SimBackendParams backend;         ///< backend.initial_q must be set (nq)
  planner::DriveProfile drive;
  ArmPlanFactory arm_plan;  ///< empty: hold the initial pose
  /// Sample the plan with the arm IK before starting and refuse an unreachable one
  /// (wbc::ConfigError naming the time); the horizon [s], 0 = no check.
  double reach_check_s = 0.0;
  /// The planner's period [s]: the mission sampled every this long (a multiple of the control
  /// period), held between samples; 0: every tick.
  double planner_period_s = 0.0;
  /// Between samples, each tick's reference is the sample carried forward by its age (as the
  /// daemon does); false: the sample held as it is.
  bool extrapolate_reference = true;
  /// Time the controller on the host clock (QP budget, stage times, qp_time_s): the run then
  /// depends on the machine's load. Off: deterministic, every stage time 0.
  bool host_timing = false;
  /// Give the controller the hand's contact force (ControllerState::hand_force_W), as a wrist
  /// force sensor would; off: the controller has none (wbc/controller/hand_force.h).
  bool hand_force_sensor = true;
};

/// What one tick did, for logs and summaries. Truth from the simulator (SimWorld::GetState, not
/// the sensors: with latency or noise on they differ).
struct TickRecord {
  double t_s = 0.0;                                    ///< simulated time of the read [s]
  int phase = 0;                                       ///< the mission's phase at t
  Eigen::Vector3d p_WG_ref = Eigen::Vector3d::Zero();  ///< quadruped CoM reference [m]
  Eigen::Vector3d p_WG = Eigen::Vector3d::Zero();      ///< quadruped CoM [m]
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();       ///< base roll, pitch, yaw (ZYX) [rad]
  double base_z_m = 0.0;                               ///< base origin height [m]
  double tilt_rad = 0.0;  ///< angle of the base z axis from the world z axis [rad]
  Eigen::Vector4d q_wheel_ref = Eigen::Vector4d::Zero();  ///< [rad]
  Eigen::Vector4d q_wheel = Eigen::Vector4d::Zero();      ///< [rad]
  Eigen::Vector3d p_WE_ref = Eigen::Vector3d::Zero();     ///< end-effector position ref, W [m]
  Eigen::Vector3d p_WE = Eigen::Vector3d::Zero();         ///< end-effector position, W [m]
  double ee_rot_err_rad = 0.0;                            ///< angle of R_WE_ref R_WE' [rad]
  /// End-effector pose in the (measured) base frame, desired and actual: the paper's Fig. 6(c)
  /// panels. Position [m], roll pitch yaw (ZYX) [rad].
  Eigen::Vector3d p_BE_ref = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_BE = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_BE_ref = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_BE = Eigen::Vector3d::Zero();
  std::array<double, kNumWheels> normal_force_n{};  ///< wheel contact normal forces [N]
  int wheels_in_contact = 0;
  double door_angle_rad = 0.0;     ///< 0 without a door [rad]
  bool ee_in_contact = false;      ///< the end effector's sphere touches something
  double ee_normal_force_n = 0.0;  ///< its contact normal force [N]
  int ee_contact_object = 0;       ///< what it touches (world_objects.h ContactObject)
  /// The hand's force row (wbc::HandForceMode as int; 0 none), its commanded force [N] and the
  /// push measured along its axis (-axis . contact force on the hand; 0 without a row) [N].
  int hand_force_mode = 0;
  double hand_force_cmd_n = 0.0;
  double hand_push_n = 0.0;
  /// The QP's torque exceeded an effort limit (beyond the solver's tolerance) and was clamped.
  bool torque_clamped = false;
  /// Some commanded joint torque is at its effort limit (clamped, or the QP's bound active).
  bool torque_at_limit = false;
  wbc::ControllerStatus status = wbc::ControllerStatus::kOk;
  wbc::qp::QpStatus qp_status = wbc::qp::QpStatus::kOptimal;
  int qp_iterations = 0;
  double qp_time_s = 0.0;  ///< controller's QP stage, host time [s] (0 without host_timing)
  double tick_s = 0.0;     ///< host time of read + controller + write (physics) [s]
  /// Host time of the controller's Update alone [s]: measured around the call and never given
  /// to the controller, so a lockstep run stays deterministic (docs/simulation.md).
  double controller_s = 0.0;
  /// Wheels the controller flagged slipping this tick (wbc/controller/wheel_slip.h) [-].
  int wheels_slipping = 0;
};

/// Roll, pitch, yaw (ZYX convention: R = Rz(yaw) Ry(pitch) Rx(roll)) [rad].
Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& R) noexcept;

class ClosedLoop {
 public:
  /// Builds the controller (with a steady host clock if setup has none), the mission and the
  /// backend, configures and activates it. Keeps `model`.
  /// Throws wbc::ConfigError for a bad setup or an unreachable arm plan.
  ClosedLoop(const wbc::Model& model, const ClosedLoopSetup& setup);

  /// One tick: read, references at t, controller, write (one physics step). Fills `record`.
  /// Returns false if the backend refused a read or write or the state is not finite.
  bool Step(TickRecord* record);

  const SimBackend& backend() const { return backend_; }
  const planner::Mission& mission() const { return *mission_; }
  /// The controller, for what a tick leaves behind (its last QP: wbcd-sim --dump-qp).
  const wbc::Controller& controller() const { return controller_; }
  /// The last tick's controller inputs, as Update saw them (for replaying recorded ticks).
  const wbc::ControllerState& last_state() const { return state_; }
  const wbc::ControllerReference& last_reference() const { return ref_; }

 private:
  const wbc::Model& model_;
  ClosedLoopSetup setup_;
  wbc::Controller controller_;
  SimBackend backend_;
  wbc::Workspace ws_;
  std::unique_ptr<planner::Mission> mission_;
  wbc::ControllerState state_;
  Eigen::VectorXd q_true_, v_true_;  // the truth of the last read (nq, nv)
  wbc::ControllerReference ref_;
  wbc::ControllerOutput out_;
  hal::State sensors_;
  hal::Command cmd_;
  wbc::ControllerReference sample_;  // the planner's last sample (planner_period_s)
  std::int64_t tick_ = 0;
  std::int64_t planner_ticks_ = 1;  // ticks per planner period
  double sample_t_ = 0.0;           // its time [s]
  std::array<int, kNumWheels> wheel_q_index_{};
  int ee_frame_ = -1;
  Eigen::VectorXd tau_max_;  // effort limits (na) [N m]
};

}  // namespace wbcd::sim
