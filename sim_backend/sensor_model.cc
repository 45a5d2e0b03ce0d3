#include "sim_backend/sensor_model.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "wbc/errors.h"

namespace wbcd::sim {

namespace {

enum Group {
  kJointPosition,
  kJointVelocity,
  kJointTorque,
  kOrientation,
  kAngularVelocity,
  kGpsPosition,
  kGpsVelocity
};

constexpr const char* kGroupNames[SensorModel::kNumGroups] = {
    "joint_position",       "joint_velocity", "joint_torque", "imu_orientation",
    "imu_angular_velocity", "gps_position",   "gps_velocity"};

// The rotation Exp(r) of a rotation vector r [rad].
Eigen::Quaterniond Exp(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle < 1e-300) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}

}  // namespace

Eigen::Ref<const Eigen::VectorXd> SensorModel::Line::Delayed() const {
  // The oldest of latency + 1 samples is the one after the newest in the ring.
  return samples.col((head + 1) % samples.cols());
}

SensorModel::SensorModel(const SensorModelParams& params, int num_joints)
    : rng_(params.seed), normal_(0.0, 1.0) {
  const SensorErrorParams* groups[kNumGroups] = {
      &params.joint_position,  &params.joint_velocity,       &params.joint_torque,
      &params.imu_orientation, &params.imu_angular_velocity, &params.gps_position,
      &params.gps_velocity};
  for (int g = 0; g < kNumGroups; ++g) {
    const SensorErrorParams& p = *groups[g];
    const std::string name = std::string("sim backend: sensors.") + kGroupNames[g];
    const int n = g <= kJointTorque ? num_joints : 3;
    if (!(p.noise_std >= 0.0) || !std::isfinite(p.noise_std)) {
      throw wbc::ConfigError(name + ".noise_std must be >= 0 and finite");
    }
    if (p.latency_periods < 0) throw wbc::ConfigError(name + ".latency_periods must be >= 0");
    if (!(p.bias.size() == 0 || p.bias.size() == 1 || p.bias.size() == n) || !p.bias.allFinite()) {
      throw wbc::ConfigError(name + ".bias must be finite with 0, 1 or " + std::to_string(n) +
                             " entries (has " + std::to_string(p.bias.size()) + ")");
    }
    Line& line = lines_[g];
    line.bias = p.bias.size() == 1   ? Eigen::VectorXd::Constant(n, p.bias(0))
                : p.bias.size() == 0 ? Eigen::VectorXd::Zero(n)
                                     : p.bias;
    line.noise_std = p.noise_std;
    line.ideal = p.noise_std == 0.0 && line.bias.isZero(0.0);
    line.samples = Eigen::MatrixXd::Zero(g == kOrientation ? 4 : n, p.latency_periods + 1);
    line.head = 0;
  }
}

double SensorModel::Noise() noexcept { return normal_(rng_); }

void SensorModel::Measure(int g, const hal::State& truth, Line* line) noexcept {
  auto out = line->samples.col(line->head);
  if (g == kOrientation) {
    Eigen::Quaterniond R = truth.imu_orientation_WB;
    if (!line->ideal) {
      Eigen::Vector3d r = line->bias;
      for (int i = 0; i < 3; ++i) r(i) += line->noise_std * Noise();
      R = truth.imu_orientation_WB * Exp(r);
    }
    out = R.coeffs();  // x y z w
    return;
  }
  switch (g) {
    case kJointPosition:
      out = truth.joint_position;
      break;
    case kJointVelocity:
      out = truth.joint_velocity;
      break;
    case kJointTorque:
      out = truth.joint_torque;
      break;
    case kAngularVelocity:
      out = truth.imu_angular_velocity_B;
      break;
    case kGpsPosition:
      out = truth.base_position_W;
      break;
    default:
      out = truth.base_velocity_W;
      break;
  }
  if (line->ideal) return;
  out += line->bias;
  if (line->noise_std > 0.0) {
    for (Eigen::Index i = 0; i < out.size(); ++i) out(i) += line->noise_std * Noise();
  }
}

void SensorModel::Reset(const hal::State& truth) noexcept {
  for (int g = 0; g < kNumGroups; ++g) {
    Line& line = lines_[g];
    line.head = 0;
    Measure(g, truth, &line);
    for (Eigen::Index c = 1; c < line.samples.cols(); ++c)
      line.samples.col(c) = line.samples.col(0);
  }
}

void SensorModel::Push(const hal::State& truth) noexcept {
  for (int g = 0; g < kNumGroups; ++g) {
    Line& line = lines_[g];
    line.head = static_cast<int>((line.head + 1) % line.samples.cols());
    Measure(g, truth, &line);
  }
}

void SensorModel::Retake(const hal::State& truth) noexcept {
  for (int g = 0; g < kNumGroups; ++g) Measure(g, truth, &lines_[g]);
}

void SensorModel::Output(hal::State* out) const noexcept {
  out->joint_position = lines_[kJointPosition].Delayed();
  out->joint_velocity = lines_[kJointVelocity].Delayed();
  out->joint_torque = lines_[kJointTorque].Delayed();
  const auto q = lines_[kOrientation].Delayed();
  out->imu_orientation_WB = Eigen::Quaterniond(q(3), q(0), q(1), q(2));
  out->imu_angular_velocity_B = lines_[kAngularVelocity].Delayed();
  out->base_position_W = lines_[kGpsPosition].Delayed();
  out->base_velocity_W = lines_[kGpsVelocity].Delayed();
}

}  // namespace wbcd::sim
