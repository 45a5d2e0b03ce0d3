#include "sim_backend/sim_backend.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "wbc/dynamics/standing_posture.h"
#include "wbc/errors.h"

namespace wbcd::sim {

SimBackend::SimBackend(const wbc::Model& model, const SimBackendParams& params)
    : model_(model), params_(params) {}

SimBackend::~SimBackend() = default;

void SimBackend::OnConfigure() {
  if (!(params_.actuator_bandwidth_hz >= 0.0) || !std::isfinite(params_.actuator_bandwidth_hz)) {
    throw wbc::ConfigError("sim backend: actuator_bandwidth_hz must be >= 0 and finite");
  }
  const Eigen::VectorXd& per_joint = params_.actuator_bandwidth_per_joint_hz;
  if (per_joint.size() != 0 && (per_joint.size() != model_.num_joints() || !per_joint.allFinite() ||
                                (per_joint.array() < 0.0).any())) {
    throw wbc::ConfigError(
        "sim backend: actuator_bandwidth_per_joint_hz needs one finite value >= 0 per joint (" +
        std::to_string(model_.num_joints()) + ")");
  }
  if (params_.initial_q.size() == 0) {
    // The neutral posture standing on its wheels: the base height from the model, as every
    // standing start takes it.
    params_.initial_q =
        wbc::StandingConfiguration(model_, model_.NeutralConfiguration().tail(model_.num_joints()),
                                   params_.world.wheel_radius_m);
  }
  if (params_.initial_v.size() == 0) params_.initial_v = Eigen::VectorXd::Zero(model_.nv());
  sensors_ = std::make_unique<SensorModel>(params_.sensors, model_.num_joints());
  world_ = std::make_unique<SimWorld>(model_, params_.world);
  world_->SetState(params_.initial_q, params_.initial_v);
  const int na = model_.num_joints();
  tau_max_.resize(na);
  for (int i = 1; i < model_.num_bodies(); ++i) {
    const wbc::Body& b = model_.bodies()[static_cast<std::size_t>(i)];
    tau_max_(b.v_index - wbc::kBaseNv) = b.limits.effort;
  }
  tau_applied_ = Eigen::VectorXd::Zero(na);
  q_ = Eigen::VectorXd::Zero(model_.nq());
  v_ = Eigen::VectorXd::Zero(model_.nv());
  // Exact discretization of tau' = 2 pi f (u - tau) over one period with u held.
  actuator_alpha_.resize(na);
  for (int i = 0; i < na; ++i) {
    const double f = per_joint.size() != 0 ? per_joint(i) : params_.actuator_bandwidth_hz;
    actuator_alpha_(i) =
        f > 0.0 ? 1.0 - std::exp(-2.0 * std::numbers::pi * f * params_.world.time_step_s) : 1.0;
  }
  truth_ = MakeState();
  MeasureTruth();
  sensors_->Reset(truth_);
}

void SimBackend::OnActivate() {
  tau_applied_.setZero();
  MeasureTruth();
  sensors_->Retake(truth_);
}

void SimBackend::OnDeactivate() {
  tau_applied_.setZero();
  world_->SetJointTorques(tau_applied_);
  MeasureTruth();
  sensors_->Retake(truth_);
}

void SimBackend::MeasureTruth() noexcept {
  world_->GetState(&q_, &v_);
  const int na = model_.num_joints();
  truth_.joint_position = q_.tail(na);
  truth_.joint_velocity = v_.tail(na);
  truth_.joint_torque = tau_applied_;
  const Eigen::Quaterniond R_WB(q_(6), q_(3), q_(4), q_(5));
  truth_.imu_orientation_WB = R_WB;
  truth_.imu_angular_velocity_B = v_.head<3>();
  truth_.base_position_W = q_.head<3>();
  truth_.base_velocity_W = R_WB * Eigen::Vector3d(v_.segment<3>(3));
}

hal::IoStatus SimBackend::OnRead(hal::TimeUs /*time_us*/, hal::State* state) noexcept {
  world_->GetState(&q_, &v_);
  if (!q_.allFinite() || !v_.allFinite()) return hal::IoStatus::kError;
  state->stamp_us =
      std::llround(static_cast<double>(world_->steps()) * params_.world.time_step_s * 1e6);
  sensors_->Output(state);
  for (int k = 0; k < hal::kNumWheels; ++k) {
    state->wheel_contact[static_cast<std::size_t>(k)] =
        world_->wheel_contacts()[static_cast<std::size_t>(k)].in_contact;
  }
  state->wheel_contact_known = true;
  return hal::IoStatus::kOk;
}

hal::IoStatus SimBackend::OnWrite(hal::TimeUs /*time_us*/, const hal::Command& command) noexcept {
  const auto& u = command.joint_torque;
  bool clamped = false;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double limited = std::clamp(u(i), -tau_max_(i), tau_max_(i));
    clamped = clamped || limited != u(i);
    tau_applied_(i) += actuator_alpha_(i) * (limited - tau_applied_(i));
  }
  if (clamped) ++torque_limit_clamps_;
  world_->SetJointTorques(tau_applied_);
  world_->Step();
  MeasureTruth();
  sensors_->Push(truth_);
  return hal::IoStatus::kOk;
}

}  // namespace wbcd::sim
