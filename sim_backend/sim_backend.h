#pragma once
// SimBackend: hal::Backend over SimWorld, the simulated TowrISIR (docs/simulation.md,
// "SimBackend").
//
// Lockstep: each Write applies the command and advances the world by exactly one control period;
// Read returns the sensors at the current simulated time. Nothing paces the calls, so the closed
// loop runs as fast as the host allows (real-time pacing belongs to the daemon's loop).
//
// Lifecycle in simulation (hal/backend.h has the table): UNCONFIGURED has no world; Configure
// builds it at the initial state given in SimBackendParams; INACTIVE is "braked": the world is
// frozen (Write refused, time does not advance) and Read gives the frozen state; ACTIVE steps the
// world on every Write. Deactivate zeroes the actuator torque.
//
// Sensors: encoders, joint torque sensors (the applied actuator torque), IMU (R_WB, w_WB_B), GPS
// (p_WBo, v_WBo in W) and wheel contacts. By default they are the paper's ideal ones, exact and
// without latency; SimBackendParams::sensors adds noise, bias and latency per group
// (sensor_model.h). Actuators: torque limits from the URDF efforts (commands are clamped and the
// clamps counted), optionally a first-order torque response per joint.

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "hal/backend.h"
#include "sim_backend/sensor_model.h"
#include "sim_backend/sim_world.h"
#include "wbc/model.h"

namespace wbcd::sim {

struct SimBackendParams {
  SimWorldParams world;
  /// initial configuration (nq); empty: the neutral posture standing on its wheels
  /// (wbc::StandingConfiguration)
  Eigen::VectorXd initial_q;
  Eigen::VectorXd initial_v;  ///< initial velocity (nv); empty: zero
  /// Bandwidth of the first-order actuator torque response [Hz]; 0 = ideal (tau = command).
  /// One value for all joints (the paper's ideal actuators are the default) ...
  double actuator_bandwidth_hz = 0.0;
  /// ... unless this has one entry per joint (na, model joint order) [Hz], 0 = ideal: the
  /// hydraulic legs, the wheel motors and the arm differ on the robot.
  Eigen::VectorXd actuator_bandwidth_per_joint_hz;
  /// Noise, bias and latency of the sensors (default: ideal).
  SensorModelParams sensors;
};

class SimBackend final : public hal::Backend {
 public:
  /// Keeps `model` (must outlive the backend). Nothing is built until Configure.
  SimBackend(const wbc::Model& model, const SimBackendParams& params);
  ~SimBackend() override;

  int num_joints() const override { return model_.num_joints(); }

  /// The world (valid after Configure): truth for tests and tools, not for the controller.
  const SimWorld& world() const { return *world_; }
  /// Ticks on which at least one joint command exceeded its effort limit and was clamped.
  std::int64_t torque_limit_clamps() const { return torque_limit_clamps_; }
  /// The torque the actuators apply now (na) [N m].
  const Eigen::VectorXd& applied_torque() const { return tau_applied_; }

 protected:
  void OnConfigure() override;
  void OnActivate() override;
  void OnDeactivate() override;
  hal::IoStatus OnRead(hal::TimeUs time_us, hal::State* state) noexcept override;
  hal::IoStatus OnWrite(hal::TimeUs time_us, const hal::Command& command) noexcept override;

 private:
  /// The exact sensor values of the world's current state into truth_.
  void MeasureTruth() noexcept;

  const wbc::Model& model_;
  SimBackendParams params_;
  std::unique_ptr<SimWorld> world_;
  std::unique_ptr<SensorModel> sensors_;
  hal::State truth_;                // exact sensors at the current step
  Eigen::VectorXd tau_max_;         // na, effort limits [N m]
  Eigen::VectorXd tau_applied_;     // na
  Eigen::VectorXd q_;               // nq, scratch for the true state
  Eigen::VectorXd v_;               // nv
  Eigen::VectorXd actuator_alpha_;  // na, first-order filter gain per step, 1 = ideal
  std::int64_t torque_limit_clamps_ = 0;
};

}  // namespace wbcd::sim
