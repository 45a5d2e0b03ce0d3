#pragma once
// SensorCanDevice: what the sensor profiles' drivers share (IMU, base position): a node that only
// sends, whose status carries a valid and an error flag and a new-sample counter
// (hal/devices/sensor_status.h). A fault is an invalid or failed sample or an EMCY code other
// than 0 (until CLEAR_FAULT); stale is the same counter for more than pdo_timeout_periods SYNCs
// (a stuck sensor, or TPDOs that repeat an old sample: docs/can.md, "Faults").

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can_backend/can_profile.h"
#include "hal/devices/sensor_status.h"

namespace hal {

/// N: the number of objects the sensor sends (its profile's TPDO object list).
template <std::size_t N>
class SensorCanDevice : public CanDevice {
 protected:
  SensorCanDevice(const CanDeviceSetup& setup, const std::array<devices::ObjectRef, N>& objects)
      : image_(setup.image), in_(ResolveSlots(image_, objects, setup, "TPDO")) {}

  /// The value of the k-th object of the profile's list.
  std::int64_t Value(std::size_t k) const noexcept { return image_.value(in_[k]); }

  CanDeviceReading Reading(const CanDecodeContext& context,
                           const devices::SensorStatus& status) noexcept {
    const bool fault = (status.flags & devices::kSensorValid) == 0 ||
                       (status.flags & devices::kSensorError) != 0 || context.emcy_code != 0;
    if (status.sequence != sequence_) {
      sequence_ = status.sequence;
      sync_of_new_sample_ = context.syncs;
    }
    const bool stale = context.syncs - sync_of_new_sample_ > context.stale_periods;
    return {fault ? DeviceHealth::kFault : DeviceHealth::kEnabled, fault, stale};
  }

 private:
  const canopen::ProcessImage& image_;
  std::array<canopen::ProcessImage::Slot, N> in_;
  std::uint8_t sequence_ = 0;            // the last new-sample counter
  std::int64_t sync_of_new_sample_ = 0;  // the bus's SYNC count when it last changed
};

}  // namespace hal
