#include "hal/can_backend/can_profile.h"

#include <cstdio>
#include <stdexcept>

#include "hal/can_backend/can_map.h"

namespace hal {

canopen::ProcessImage::Slot ResolveSlot(const canopen::ProcessImage& image,
                                        const devices::ObjectRef& object,
                                        const CanDeviceSetup& setup, const char* direction) {
  const auto slot = image.Find(object.index, object.sub);
  if (!slot) {
    char obj[16];
    std::snprintf(obj, sizeof(obj), "0x%04X:%u", object.index, object.sub);
    throw std::runtime_error(setup.where + ": profile " + setup.config.profile->name +
                             " needs object " + obj + " in a " + direction +
                             ", which the map's layout lacks");
  }
  return *slot;
}

devices::JointScaling JointScalingOf(const CanDeviceConfig& config, double max_torque_nm) noexcept {
  devices::JointScaling s;
  s.counts_per_rad = config.scaling.counts_per_rad;
  s.direction = config.scaling.direction < 0 ? -1 : 1;
  s.offset_rad = config.scaling.offset_rad;
  s.rated_torque_nm = config.scaling.rated_torque_nm;
  s.nm_per_lsb = config.scaling.torque_lsb_nm;
  s.max_torque_nm = max_torque_nm;
  return s;
}

}  // namespace hal
