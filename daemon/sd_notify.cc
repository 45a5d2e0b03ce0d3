#include "daemon/sd_notify.h"

#include <systemd/sd-daemon.h>

namespace wbcd {

void NotifyReady(const std::string& status) { sd_notify(0, ("READY=1\nSTATUS=" + status).c_str()); }

void NotifyStopping() { sd_notify(0, "STOPPING=1"); }

void NotifyStatus(const std::string& status) { sd_notify(0, ("STATUS=" + status).c_str()); }

void NotifyWatchdog() { sd_notify(0, "WATCHDOG=1"); }

std::int64_t WatchdogPingIntervalUs() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) <= 0) return 0;
  return static_cast<std::int64_t>(usec / 2);
}

bool WatchdogPinger::Update(std::uint64_t heartbeat, std::int64_t now_us) {
  if (interval_us_ <= 0 || heartbeat == last_heartbeat_) return false;
  if (now_us - last_ping_us_ < interval_us_) return false;
  last_heartbeat_ = heartbeat;
  last_ping_us_ = now_us;
  ++pings_;
  NotifyWatchdog();
  return true;
}

}  // namespace wbcd
