#pragma once
// rig::SensorNode: what the rig's sensor nodes share (IMU, base position): a sample per cycle
// with the valid flag and the new-sample counter (hal/devices/sensor_status.h), and the stuck
// sensor that repeats its last sample and counter. A sensor has no fault state: its injected
// fault is its EMCY alone.

#include <cstdint>

#include "hal/devices/sensor_status.h"
#include "sim_backend/rig/node_device.h"

namespace rig {

class SensorNode : public NodeDevice {
 public:
  void set_stuck(bool stuck) noexcept override { stuck_ = stuck; }
  std::string State() const override { return stuck_ ? "stuck" : "sampling"; }

 protected:
  /// The status of a new sample, or false while stuck (the objects keep the last one).
  bool NextSample(hal::devices::SensorStatus* status) noexcept {
    if (stuck_) return false;
    *status = {hal::devices::kSensorValid, ++sequence_};
    return true;
  }

 private:
  bool stuck_ = false;
  std::uint8_t sequence_ = 0;
};

}  // namespace rig
