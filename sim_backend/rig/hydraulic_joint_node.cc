#include "sim_backend/rig/hydraulic_joint_node.h"

#include <algorithm>
#include <cmath>

#include "hal/devices/hydraulic_joint.h"
#include "sim_backend/rig/hydraulic_joint_device.h"
#include "sim_backend/rig/joint_node_device.h"

namespace rig {
namespace {

namespace hyd = hal::devices::hydraulic;

class HydraulicJointNode final : public JointNodeDevice<HydraulicJointDevice> {
 public:
  explicit HydraulicJointNode(const NodeDeviceSetup& setup)
      : JointNodeDevice(setup, Config(setup)) {}

  void AddObjects(ObjectDictionary& od) override {
    const auto ro = Access::kReadOnly;
    const auto rw = Access::kReadWrite;
    od.Add(hyd::kControlWord, 0, ObjectType::kU16, 0, rw, true);
    od.Add(hyd::kStatusWord, 0, ObjectType::kU16, device_.status_word(), ro, true);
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
    od.Add(hyd::kSupplyPressure, 0, ObjectType::kU16, device_.supply_pressure(), ro, true);
  }

  Actuation Actuate(const ObjectDictionary& od) noexcept override {
    device_.OnControlWord(static_cast<std::uint16_t>(od.Get(hyd::kControlWord, 0)));
    device_.OnTorqueSetpoint(static_cast<std::int16_t>(od.Get(hyd::kTorqueSetpoint, 0)));
    device_.Step();
    return {enabled(), hal::devices::ModelTorqueFromDevice(scaling_, device_.actuator_torque_nm())};
  }

  void Measure(const hal::State& state, double held_tau_nm,
               ObjectDictionary& od) noexcept override {
    MeasureEncoder(state);
    device_.SetHeldTorque(hal::devices::DeviceTorqueFromModel(scaling_, held_tau_nm));
    od.Set(hyd::kStatusWord, 0, device_.status_word());
    od.Set(hyd::kErrorCode, 0, device_.error_code());
    od.Set(hyd::kPositionActual, 0, device_.position_actual());
    od.Set(hyd::kVelocityActual, 0, device_.velocity_actual());
    od.Set(hyd::kTorqueActual, 0, device_.torque_actual());
    od.Set(hyd::kPressureA, 0, device_.pressure_a());
    od.Set(hyd::kPressureB, 0, device_.pressure_b());
  }

  bool enabled() const noexcept override {
    return device_.joint_mode() == HydraulicJointDevice::JointMode::kTorque;
  }

 private:
  static HydraulicJointDevice::Config Config(const NodeDeviceSetup& setup) {
    HydraulicJointDevice::Config c;
    c.cycle_s = setup.period_s;
    c.torque_bandwidth_hz = setup.hydraulic_bandwidth_hz;
    c.nm_per_lsb = setup.scaling.nm_per_lsb;
    c.max_torque_nm = setup.scaling.max_torque_nm;
    return c;
  }
};

std::unique_ptr<NodeDevice> Make(const NodeDeviceSetup& setup) {
  return std::make_unique<HydraulicJointNode>(setup);
}

}  // namespace

const RigProfile kHydraulicJointNodeProfile = {"hydraulic_joint", &Make};

}  // namespace rig
