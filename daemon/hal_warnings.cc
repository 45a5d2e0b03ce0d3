#include "daemon/hal_warnings.h"

#include <algorithm>
#include <cstdio>
#include <utility>

namespace wbcd {

namespace {

// "NAME: N WHAT, T since start" when `total` grew past `*warned`, which it then becomes.
void Count(const std::string& name, std::int64_t total, const char* what, std::int64_t* warned,
           std::vector<std::string>* lines) {
  if (total <= *warned) return;
  lines->push_back(name + ": " + std::to_string(total - *warned) + " " + what + ", " +
                   std::to_string(total) + " since start");
  *warned = total;
}

std::size_t Rows(std::size_t names, std::int32_t reported) {
  return std::min(names, static_cast<std::size_t>(std::max(reported, 0)));
}

}  // namespace

HalWarnings::HalWarnings(std::vector<std::string> device_names, std::vector<std::string> bus_names,
                         std::int64_t period_us)
    : devices_(std::move(device_names)),
      buses_(std::move(bus_names)),
      device_bad_(devices_.size(), 0),
      device_resets_(devices_.size(), 0),
      bus_dropped_(buses_.size(), 0),
      bus_bad_(buses_.size(), 0),
      period_us_(period_us) {}

std::vector<std::string> HalWarnings::Update(const hal::HealthReport& report, std::int64_t now_us) {
  std::vector<std::string> lines;
  if (now_us < next_us_) return lines;
  for (std::size_t k = 0; k < Rows(devices_.size(), report.num_devices); ++k) {
    const hal::DeviceReport& d = report.devices[k];
    const std::size_t before = lines.size();
    Count(devices_[k], d.bad_frames, "frame(s) that did not decode (dropped)", &device_bad_[k],
          &lines);
    if (lines.size() > before) {
      char latest[48];
      std::snprintf(latest, sizeof(latest), "; the latest id 0x%03X, %u bytes",
                    static_cast<unsigned>(d.last_bad_frame_id),
                    static_cast<unsigned>(d.last_bad_frame_len));
      lines.back() += latest;
    }
    Count(devices_[k], d.resets,
          "reset(s) after operational: its configuration is lost, it stays pre-operational "
          "until wbcd is restarted",
          &device_resets_[k], &lines);
  }
  for (std::size_t k = 0; k < Rows(buses_.size(), report.num_buses); ++k) {
    const hal::BusReport& b = report.buses[k];
    Count(buses_[k], b.rx_dropped, "frame(s) dropped by the kernel's receive queue (SO_RXQ_OVFL)",
          &bus_dropped_[k], &lines);
    Count(buses_[k], b.bad_frames, "read(s) that were not a frame of any node (dropped)",
          &bus_bad_[k], &lines);
  }
  if (!lines.empty()) next_us_ = now_us + period_us_;
  return lines;
}

}  // namespace wbcd
