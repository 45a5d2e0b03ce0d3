#include "hal/backend.h"

#include <stdexcept>
#include <string>

namespace hal {

namespace {

void Require(LifecycleState actual, LifecycleState expected, const char* transition) {
  if (actual != expected) {
    throw std::logic_error(std::string("hal::Backend::") + transition + " from " +
                           ToString(actual) + " (needs " + ToString(expected) + ")");
  }
}

}  // namespace

const char* ToString(LifecycleState state) {
  switch (state) {
    case LifecycleState::kUnconfigured:
      return "UNCONFIGURED";
    case LifecycleState::kInactive:
      return "INACTIVE";
    case LifecycleState::kActive:
      return "ACTIVE";
  }
  return "?";
}

const char* ToString(IoStatus status) {
  switch (status) {
    case IoStatus::kOk:
      return "ok";
    case IoStatus::kNotAllowed:
      return "not_allowed";
    case IoStatus::kSizeMismatch:
      return "size_mismatch";
    case IoStatus::kInvalidValue:
      return "invalid_value";
    case IoStatus::kError:
      return "error";
  }
  return "?";
}

void Backend::Configure() {
  Require(state_, LifecycleState::kUnconfigured, "Configure");
  OnConfigure();
  state_ = LifecycleState::kInactive;
}

void Backend::Activate() {
  Require(state_, LifecycleState::kInactive, "Activate");
  OnActivate();
  state_ = LifecycleState::kActive;
}

void Backend::Deactivate() {
  Require(state_, LifecycleState::kActive, "Deactivate");
  OnDeactivate();
  state_ = LifecycleState::kInactive;
}

IoStatus Backend::Read(TimeUs time_us, State* state) noexcept {
  if (state_ == LifecycleState::kUnconfigured) return IoStatus::kNotAllowed;
  const Eigen::Index n = num_joints();
  if (state == nullptr || state->joint_position.size() != n || state->joint_velocity.size() != n ||
      state->joint_torque.size() != n) {
    return IoStatus::kSizeMismatch;
  }
  return OnRead(time_us, state);
}

IoStatus Backend::Write(TimeUs time_us, const Command& command) noexcept {
  if (state_ != LifecycleState::kActive) return IoStatus::kNotAllowed;
  if (command.joint_torque.size() != num_joints()) return IoStatus::kSizeMismatch;
  if (!command.joint_torque.allFinite()) return IoStatus::kInvalidValue;
  return OnWrite(time_us, command);
}

IoStatus Backend::Idle(TimeUs time_us) noexcept {
  if (state_ == LifecycleState::kUnconfigured) return IoStatus::kNotAllowed;
  return OnIdle(time_us);
}

State Backend::MakeState() const {
  State s;
  s.joint_position = Eigen::VectorXd::Zero(num_joints());
  s.joint_velocity = Eigen::VectorXd::Zero(num_joints());
  s.joint_torque = Eigen::VectorXd::Zero(num_joints());
  return s;
}

Command Backend::MakeCommand() const {
  Command c;
  c.joint_torque = Eigen::VectorXd::Zero(num_joints());
  return c;
}

}  // namespace hal
