#include "sim_backend/rig/rig_node.h"

#include <algorithm>
#include <cmath>

#include "hal/devices/base_position_node.h"
#include "hal/devices/cia402.h"
#include "hal/devices/emergency.h"
#include "hal/devices/hydraulic_joint.h"
#include "hal/devices/imu_node.h"

namespace rig {

namespace c402 = hal::devices::cia402;
namespace hyd = hal::devices::hydraulic;
using hal::CanProfile;

RigNode::RigNode(const hal::CanDeviceConfig& config, hal::can::Bus* bus, bool fd, double period_s,
                 double max_torque_nm, double bandwidth_hz)
    : config_(config), gate_(bus) {
  scaling_.counts_per_rad = config.scaling.counts_per_rad;
  scaling_.direction = config.scaling.direction < 0 ? -1 : 1;
  scaling_.offset_rad = config.scaling.offset_rad;
  scaling_.rated_torque_nm = config.scaling.rated_torque_nm;
  scaling_.nm_per_lsb = config.scaling.torque_lsb_nm;
  scaling_.max_torque_nm = max_torque_nm;
  CanopenSlaveOptions o;
  o.device_name = "wbcd-rig " + config.name;
  o.fd = fd;
  o.device_type = config.profile == CanProfile::kCia402Drive ? 0x00020192u : 0u;
  slave_ = std::make_unique<CanopenSlave>(&gate_, config.node_id, o);
  if (config.profile == CanProfile::kCia402Drive) {
    Cia402Device::Config c;
    c.rated_torque_mnm = static_cast<std::uint32_t>(std::lround(scaling_.rated_torque_nm * 1e3));
    c.max_torque_permille = static_cast<std::uint16_t>(
        std::min(32767.0, std::round(1000.0 * max_torque_nm / scaling_.rated_torque_nm)));
    drive_ = std::make_unique<Cia402Device>(c);
  } else if (config.profile == CanProfile::kHydraulicJoint) {
    HydraulicJointDevice::Config c;
    c.cycle_s = period_s;
    c.torque_bandwidth_hz = bandwidth_hz;
    c.nm_per_lsb = scaling_.nm_per_lsb;
    c.max_torque_nm = max_torque_nm;
    hydraulic_ = std::make_unique<HydraulicJointDevice>(c);
  }
  AddProfileObjects();
}

void RigNode::AddProfileObjects() {
  ObjectDictionary& od = slave_->od();
  const auto ro = Access::kReadOnly;
  const auto rw = Access::kReadWrite;
  switch (config_.profile) {
    case CanProfile::kCia402Drive:
      od.Add(c402::kControlword, 0, ObjectType::kU16, 0, rw, true);
      od.Add(c402::kStatusword, 0, ObjectType::kU16, drive_->statusword(), ro, true);
      od.Add(c402::kModesOfOperation, 0, ObjectType::kI8, 0, rw);
      od.Add(c402::kModesOfOperationDisplay, 0, ObjectType::kI8, 0, ro);
      od.Add(c402::kPositionActual, 0, ObjectType::kI32, 0, ro, true);
      od.Add(c402::kVelocityActual, 0, ObjectType::kI32, 0, ro, true);
      od.Add(c402::kTargetTorque, 0, ObjectType::kI16, 0, rw, true);
      od.Add(c402::kTorqueActual, 0, ObjectType::kI16, 0, ro, true);
      od.Add(c402::kMaxTorque, 0, ObjectType::kU16, drive_->config().max_torque_permille, ro);
      od.Add(c402::kRatedTorque, 0, ObjectType::kU32, drive_->config().rated_torque_mnm, ro);
      od.Add(c402::kErrorCode, 0, ObjectType::kU16, 0, ro);
      // The mode written by SDO reaches the device at once (0x6061 then shows it).
      od.SetWrittenHook(c402::kModesOfOperation, 0, [this] {
        drive_->OnModesOfOperation(
            static_cast<std::int8_t>(slave_->od().Get(c402::kModesOfOperation, 0)));
        slave_->od().Set(c402::kModesOfOperationDisplay, 0, drive_->modes_of_operation_display());
      });
      break;
    case CanProfile::kHydraulicJoint:
      od.Add(hyd::kControlWord, 0, ObjectType::kU16, 0, rw, true);
      od.Add(hyd::kStatusWord, 0, ObjectType::kU16, hydraulic_->status_word(), ro, true);
      od.Add(hyd::kErrorCode, 0, ObjectType::kU16, 0, ro);
      od.Add(hyd::kTorqueSetpoint, 0, ObjectType::kI16, 0, rw, true);
      od.Add(hyd::kTorqueLsb, 0, ObjectType::kU16, std::lround(scaling_.nm_per_lsb * 1e3), ro);
      od.Add(hyd::kMaxTorque, 0, ObjectType::kU16,
             std::lround(std::min(65535.0, scaling_.max_torque_nm / scaling_.nm_per_lsb)), ro);
      od.Add(hyd::kPositionActual, 0, ObjectType::kI32, 0, ro, true);
      od.Add(hyd::kVelocityActual, 0, ObjectType::kI32, 0, ro, true);
      od.Add(hyd::kTorqueActual, 0, ObjectType::kI16, 0, ro, true);
      od.Add(hyd::kPressureA, 0, ObjectType::kU16, 0, ro, true);
      od.Add(hyd::kPressureB, 0, ObjectType::kU16, 0, ro, true);
      od.Add(hyd::kSupplyPressure, 0, ObjectType::kU16, hydraulic_->supply_pressure(), ro, true);
      break;
    case CanProfile::kImu:
      for (std::uint8_t k = 1; k <= 4; ++k) {
        od.Add(hal::devices::imu::kOrientation, k, ObjectType::kI16, 0, ro, true);
      }
      for (std::uint8_t k = 1; k <= 3; ++k) {
        od.Add(hal::devices::imu::kAngularVelocity, k, ObjectType::kI16, 0, ro, true);
      }
      od.Add(hal::devices::imu::kStatus, 0, ObjectType::kU16, 0, ro, true);
      break;
    case CanProfile::kBasePosition:
      for (std::uint8_t k = 1; k <= 3; ++k) {
        od.Add(hal::devices::base_position::kPosition, k, ObjectType::kI32, 0, ro, true);
        od.Add(hal::devices::base_position::kVelocity, k, ObjectType::kI16, 0, ro, true);
      }
      od.Add(hal::devices::base_position::kStatus, 0, ObjectType::kU16, 0, ro, true);
      break;
  }
  slave_->set_on_master_heartbeat_lost([this] {
    // The daemon is gone (or cannot reach us): the drive faults, the valve closes.
    if (drive_) drive_->OnMasterHeartbeatLost();
    if (hydraulic_) hydraulic_->OnMasterHeartbeatLost();
  });
}

Actuation RigNode::Actuate() noexcept {
  const ObjectDictionary& od = slave_->od();
  Actuation a;
  if (drive_) {
    drive_->OnControlword(static_cast<std::uint16_t>(od.Get(c402::kControlword, 0)));
    drive_->OnTargetTorque(static_cast<std::int16_t>(od.Get(c402::kTargetTorque, 0)));
    drive_->Step();
    a.torque = drive_->torque_enabled();
    a.tau_nm = hal::devices::ModelTorqueFromDevice(
        scaling_, drive_->applied_torque_fraction() * scaling_.rated_torque_nm);
  } else if (hydraulic_) {
    hydraulic_->OnControlWord(static_cast<std::uint16_t>(od.Get(hyd::kControlWord, 0)));
    hydraulic_->OnTorqueSetpoint(static_cast<std::int16_t>(od.Get(hyd::kTorqueSetpoint, 0)));
    hydraulic_->Step();
    a.torque = hydraulic_->joint_mode() == HydraulicJointDevice::JointMode::kTorque;
    a.tau_nm = hal::devices::ModelTorqueFromDevice(scaling_, hydraulic_->actuator_torque_nm());
  }
  return a;
}

void RigNode::Measure(const hal::State& state, double held_tau_nm) noexcept {
  ObjectDictionary& od = slave_->od();
  if (is_joint()) {
    const auto j = static_cast<Eigen::Index>(config_.joint);
    const std::int32_t q = hal::devices::CountsFromPosition(scaling_, state.joint_position(j));
    const std::int32_t qd = hal::devices::CountsFromVelocity(scaling_, state.joint_velocity(j));
    if (drive_) {
      drive_->SetPositionActual(q);
      drive_->SetVelocityActual(qd);
      od.Set(c402::kStatusword, 0, drive_->statusword());
      od.Set(c402::kModesOfOperationDisplay, 0, drive_->modes_of_operation_display());
      od.Set(c402::kPositionActual, 0, drive_->position_actual());
      od.Set(c402::kVelocityActual, 0, drive_->velocity_actual());
      od.Set(c402::kTorqueActual, 0, drive_->torque_actual());
      od.Set(c402::kErrorCode, 0, drive_->error_code());
    } else {
      hydraulic_->SetPositionActual(q);
      hydraulic_->SetVelocityActual(qd);
      hydraulic_->SetHeldTorque(hal::devices::DeviceTorqueFromModel(scaling_, held_tau_nm));
      od.Set(hyd::kStatusWord, 0, hydraulic_->status_word());
      od.Set(hyd::kErrorCode, 0, hydraulic_->error_code());
      od.Set(hyd::kPositionActual, 0, hydraulic_->position_actual());
      od.Set(hyd::kVelocityActual, 0, hydraulic_->velocity_actual());
      od.Set(hyd::kTorqueActual, 0, hydraulic_->torque_actual());
      od.Set(hyd::kPressureA, 0, hydraulic_->pressure_a());
      od.Set(hyd::kPressureB, 0, hydraulic_->pressure_b());
    }
    return;
  }
  if (stuck_) return;  // a stuck sensor node repeats its last sample (and sequence)
  ++sequence_;
  const hal::devices::SensorStatus status{hal::devices::kSensorValid, sequence_};
  if (config_.profile == CanProfile::kImu) {
    hal::devices::ImuSample s;
    const Eigen::Quaterniond q = state.imu_orientation_WB.normalized();
    s.q_WB_wxyz = {q.w(), q.x(), q.y(), q.z()};
    for (int k = 0; k < 3; ++k) s.w_WB_B[k] = state.imu_angular_velocity_B(k);
    s.status = status;
    const hal::devices::ImuObjects o = hal::devices::EncodeImu(s);
    for (std::uint8_t k = 0; k < 4; ++k) {
      od.Set(hal::devices::imu::kOrientation, k + 1, o.q_WB_wxyz[k]);
    }
    for (std::uint8_t k = 0; k < 3; ++k) {
      od.Set(hal::devices::imu::kAngularVelocity, k + 1, o.w_WB_B[k]);
    }
    od.Set(hal::devices::imu::kStatus, 0, o.status);
  } else {
    hal::devices::BasePositionSample s;
    for (int k = 0; k < 3; ++k) {
      s.p_WBo_W[k] = state.base_position_W(k);
      s.v_WBo_W[k] = state.base_velocity_W(k);
    }
    s.status = status;
    const hal::devices::BasePositionObjects o = hal::devices::EncodeBasePosition(s);
    for (std::uint8_t k = 0; k < 3; ++k) {
      od.Set(hal::devices::base_position::kPosition, k + 1, o.p_WBo_W[k]);
      od.Set(hal::devices::base_position::kVelocity, k + 1, o.v_WBo_W[k]);
    }
    od.Set(hal::devices::base_position::kStatus, 0, o.status);
  }
}

void RigNode::FlushEmcy() {
  hal::devices::Emcy e;
  while ((drive_ && drive_->TakeEmcy(&e)) || (hydraulic_ && hydraulic_->TakeEmcy(&e))) {
    slave_->SendEmcy(e.error_code, e.error_register);
  }
}

void RigNode::InjectFault(std::uint16_t code) {
  if (drive_) drive_->InjectFault(code);
  if (hydraulic_) hydraulic_->InjectFault(code);
  if (!drive_ && !hydraulic_) SendEmcy(code);  // a sensor node's fault is its EMCY
}

void RigNode::SendEmcy(std::uint16_t code) {
  slave_->SendEmcy(code, hal::devices::ErrorRegisterFor(code));
}

void RigNode::set_stuck(bool stuck) {
  stuck_ = stuck;
  if (drive_) drive_->StickPositionSensor(stuck);
  if (hydraulic_) hydraulic_->StickPositionSensor(stuck);
}

void RigNode::set_silent(bool silent) {
  silent_ = silent;
  gate_.set_closed(silent_ || bus_off_);
}

void RigNode::set_bus_off(bool off) {
  bus_off_ = off;
  gate_.set_closed(silent_ || bus_off_);
}

std::string RigNode::DeviceState() const {
  if (drive_) return hal::devices::ToString(drive_->state());
  if (hydraulic_) return hal::devices::ToString(hydraulic_->state());
  return stuck_ ? "stuck" : "sampling";
}

bool RigNode::enabled() const {
  if (drive_) return drive_->torque_enabled();
  if (hydraulic_) return hydraulic_->joint_mode() == HydraulicJointDevice::JointMode::kTorque;
  return true;
}

}  // namespace rig
