#pragma once
// The journal's account of what the backend counted that is wrong but is no fault by itself, or
// not only one: a node's frames that did not decode (a PDO of the wrong length, a short EMCY or
// heartbeat: hal::DeviceReport::bad_frames), a node's reset (boot-up after operational: it lost
// its configuration, hal::FaultKind::kDeviceReset), a bus's frames the kernel dropped on
// receive (SO_RXQ_OVFL) and its reads that were not a frame of any node (hal::BusReport). Each
// says something is wrong on the wire, in a node or in the robot PC (firmware, a mapping, a
// power supply, termination, a starved socket): the line names the node or bus, and for bad
// frames the latest id. At most one round of lines per period, so that a node sending garbage
// every tick cannot flood the journal; the counts in between are summed into the next line.
// The LCM thread's, not the tick's (it allocates).

#include <cstdint>
#include <string>
#include <vector>

#include "hal/health.h"

namespace wbcd {

class HalWarnings {
 public:
  /// `device_names`, `bus_names`: hal::Backend::device_names(), bus_names(), in report order.
  explicit HalWarnings(std::vector<std::string> device_names = {},
                       std::vector<std::string> bus_names = {}, std::int64_t period_us = 1'000'000);

  /// The lines for `report` at `now_us` [us, CLOCK_MONOTONIC]: one per count that grew since
  /// its last line; none when none did or the last lines were less than a period ago.
  std::vector<std::string> Update(const hal::HealthReport& report, std::int64_t now_us);

 private:
  std::vector<std::string> devices_;
  std::vector<std::string> buses_;
  // The counts at their last line: per device bad_frames and resets, per bus rx_dropped and
  // bad_frames.
  std::vector<std::int64_t> device_bad_;
  std::vector<std::int64_t> device_resets_;
  std::vector<std::int64_t> bus_dropped_;
  std::vector<std::int64_t> bus_bad_;
  std::int64_t period_us_;
  std::int64_t next_us_ = 0;  // no lines before this time [us]
};

}  // namespace wbcd
