#pragma once
// ClosedLoop: wbc::Controller driving SimBackend in lockstep, one control period per Step, with
// the straight flat-ground drive references of issue 6 (the planner's missions will replace
// them). Ideal sensors: the controller state is read straight from hal::State.
//
// References, all moved forward by the drive's x(t) along world x: the initial quadruped CoM,
// the nominal posture, the initial end-effector pose and the initial wheel angles (x / r, v / r,
// a / r). This is the drive of test/sim/closed_loop_test.cc, as a library for wbcd-sim.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>

#include "sim_backend/sim_backend.h"
#include "wbc/controller/controller.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbcd::sim {

/// Straight drive along world x: 0 to speed_m_s at constant accel_m_s2, then constant speed.
struct DriveProfile {
  double speed_m_s = 0.0;   ///< cruise speed [m/s]
  double accel_m_s2 = 0.5;  ///< ramp acceleration [m/s^2], > 0
  double ramp_s() const { return speed_m_s / accel_m_s2; }
  double a(double t) const { return t < ramp_s() ? accel_m_s2 : 0.0; }
  double v(double t) const { return t < ramp_s() ? accel_m_s2 * t : speed_m_s; }
  double x(double t) const;
};

struct ClosedLoopSetup {
  wbc::ControllerSetup controller;
  Eigen::VectorXd nominal_posture;  ///< posture reference (na) [rad]
  SimBackendParams backend;         ///< backend.initial_q must be set (nq)
  DriveProfile drive;
};

/// What one tick did, for logs and summaries. Truth from the simulator (ideal sensors).
struct TickRecord {
  double t_s = 0.0;                                    ///< simulated time of the read [s]
  Eigen::Vector3d p_WG_ref = Eigen::Vector3d::Zero();  ///< quadruped CoM reference [m]
  Eigen::Vector3d p_WG = Eigen::Vector3d::Zero();      ///< quadruped CoM [m]
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();       ///< base roll, pitch, yaw (ZYX) [rad]
  double base_z_m = 0.0;                               ///< base origin height [m]
  double tilt_rad = 0.0;  ///< angle of the base z axis from the world z axis [rad]
  Eigen::Vector4d q_wheel_ref = Eigen::Vector4d::Zero();  ///< [rad]
  Eigen::Vector4d q_wheel = Eigen::Vector4d::Zero();      ///< [rad]
  Eigen::Vector3d p_WE_ref = Eigen::Vector3d::Zero();     ///< end-effector position ref [m]
  Eigen::Vector3d p_WE = Eigen::Vector3d::Zero();         ///< end-effector position [m]
  std::array<double, kNumWheels> normal_force_n{};        ///< wheel contact normal forces [N]
  int wheels_in_contact = 0;
  wbc::ControllerStatus status = wbc::ControllerStatus::kOk;
  wbc::qp::QpStatus qp_status = wbc::qp::QpStatus::kOptimal;
  int qp_iterations = 0;
  double qp_time_s = 0.0;  ///< controller's QP stage, host time [s]
  double tick_s = 0.0;     ///< host time of read + controller + write (physics) [s]
};

/// q (nq) and v (nv) in wbc conventions (wbc/model.h) from ideal sensors: the base pose from the
/// GPS and the IMU, the base twist in base axes, the joints in the model's order. Allocation-free
/// for sized q and v. (With real sensors this is the daemon's estimator's job.)
void StateFromSensors(const hal::State& sensors, Eigen::VectorXd* q, Eigen::VectorXd* v) noexcept;

class ClosedLoop {
 public:
  /// Builds the controller (with a steady host clock if setup has none) and the backend,
  /// configures and activates it. Keeps `model`.
  /// Throws wbc::ConfigError for a bad setup.
  ClosedLoop(const wbc::Model& model, const ClosedLoopSetup& setup);

  /// One tick: read, references at t, controller, write (one physics step). Fills `record`.
  /// Returns false if the backend refused a read or write or the state is not finite.
  bool Step(TickRecord* record);

  const SimBackend& backend() const { return backend_; }

 private:
  const wbc::Model& model_;
  ClosedLoopSetup setup_;
  wbc::Controller controller_;
  SimBackend backend_;
  wbc::Workspace ws_;
  wbc::ControllerState state_;
  wbc::ControllerReference ref_;
  wbc::ControllerOutput out_;
  hal::State sensors_;
  hal::Command cmd_;
  Eigen::Vector3d p_WG0_;
  Eigen::Vector3d p_WE0_;
  Eigen::Vector4d q_wheel0_;
  std::array<int, kNumWheels> wheel_q_index_{};
  int ee_frame_ = -1;
};

}  // namespace wbcd::sim
