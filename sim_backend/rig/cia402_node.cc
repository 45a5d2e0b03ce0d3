#include "sim_backend/rig/cia402_node.h"

#include <algorithm>
#include <cmath>

#include "hal/devices/cia402.h"
#include "sim_backend/rig/cia402_device.h"
#include "sim_backend/rig/joint_node_device.h"

namespace rig {
namespace {

namespace c402 = hal::devices::cia402;

class Cia402Node final : public JointNodeDevice<Cia402Device> {
 public:
  explicit Cia402Node(const NodeDeviceSetup& setup)
      : JointNodeDevice(setup, Config(setup.scaling)) {}

  void AddObjects(ObjectDictionary& od) override {
    const auto ro = Access::kReadOnly;
    const auto rw = Access::kReadWrite;
    od.Add(c402::kControlword, 0, ObjectType::kU16, 0, rw, true);
    od.Add(c402::kStatusword, 0, ObjectType::kU16, device_.statusword(), ro, true);
    od.Add(c402::kModesOfOperation, 0, ObjectType::kI8, 0, rw);
    od.Add(c402::kModesOfOperationDisplay, 0, ObjectType::kI8, 0, ro);
    od.Add(c402::kPositionActual, 0, ObjectType::kI32, 0, ro, true);
    od.Add(c402::kVelocityActual, 0, ObjectType::kI32, 0, ro, true);
    od.Add(c402::kTargetTorque, 0, ObjectType::kI16, 0, rw, true);
    od.Add(c402::kTorqueActual, 0, ObjectType::kI16, 0, ro, true);
    od.Add(c402::kMaxTorque, 0, ObjectType::kU16, device_.config().max_torque_permille, ro);
    od.Add(c402::kRatedTorque, 0, ObjectType::kU32, device_.config().rated_torque_mnm, ro);
    od.Add(c402::kErrorCode, 0, ObjectType::kU16, 0, ro);
    // The mode written by SDO reaches the device at once (0x6061 then shows it).
    od.SetWrittenHook(c402::kModesOfOperation, 0, [this, &od] {
      device_.OnModesOfOperation(static_cast<std::int8_t>(od.Get(c402::kModesOfOperation, 0)));
      od.Set(c402::kModesOfOperationDisplay, 0, device_.modes_of_operation_display());
    });
  }

  Actuation Actuate(const ObjectDictionary& od) noexcept override {
    device_.OnControlword(static_cast<std::uint16_t>(od.Get(c402::kControlword, 0)));
    device_.OnTargetTorque(static_cast<std::int16_t>(od.Get(c402::kTargetTorque, 0)));
    device_.Step();
    return {device_.torque_enabled(),
            hal::devices::ModelTorqueFromDevice(
                scaling_, device_.applied_torque_fraction() * scaling_.rated_torque_nm)};
  }

  void Measure(const hal::State& state, double /*held_tau_nm*/,
               ObjectDictionary& od) noexcept override {
    MeasureEncoder(state);
    od.Set(c402::kStatusword, 0, device_.statusword());
    od.Set(c402::kModesOfOperationDisplay, 0, device_.modes_of_operation_display());
    od.Set(c402::kPositionActual, 0, device_.position_actual());
    od.Set(c402::kVelocityActual, 0, device_.velocity_actual());
    od.Set(c402::kTorqueActual, 0, device_.torque_actual());
    od.Set(c402::kErrorCode, 0, device_.error_code());
  }

  bool enabled() const noexcept override { return device_.torque_enabled(); }

 private:
  // The drive's 0x6076 and 0x6072 from the map's rated torque and the joint's effort limit.
  static Cia402Device::Config Config(const hal::devices::JointScaling& s) {
    Cia402Device::Config c;
    c.rated_torque_mnm = static_cast<std::uint32_t>(std::lround(s.rated_torque_nm * 1e3));
    c.max_torque_permille = static_cast<std::uint16_t>(
        std::min(32767.0, std::round(1000.0 * s.max_torque_nm / s.rated_torque_nm)));
    return c;
  }
};

std::unique_ptr<NodeDevice> Make(const NodeDeviceSetup& setup) {
  return std::make_unique<Cia402Node>(setup);
}

}  // namespace

const RigProfile kCia402NodeProfile = {"cia402_drive", &Make};

}  // namespace rig
