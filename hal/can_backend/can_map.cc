#include "hal/can_backend/can_map.h"

#include "hal/can/frame.h"

namespace hal {

std::vector<can::FrameShape> CycleFrames(const CanMap& map, int bus) {
  const bool fd = map.buses[static_cast<std::size_t>(bus)].fd;
  std::vector<can::FrameShape> frames = {{0, false, false}};  // SYNC (no counter), classical
  for (const CanDeviceConfig& d : map.devices) {
    if (d.bus != bus) continue;
    for (const auto* list : {&d.rpdos, &d.tpdos}) {
      for (const PdoConfig& p : *list) {
        // On an FD bus the PDOs travel as FD frames (with BRS when a data rate is set).
        const auto bytes = static_cast<std::uint8_t>(p.bytes());
        frames.push_back({fd ? can::FdLengthFor(bytes) : bytes, fd, false});
      }
    }
  }
  return frames;
}

}  // namespace hal
