#pragma once
// systemd readiness and watchdog (sd_notify(3); docs/daemon.md, "systemd"). libsystemd's
// sd_notify is a no-op without NOTIFY_SOCKET (not started by systemd, tests). Never called from
// the RT thread: it is a socket send. The main thread pings WATCHDOG only while the RT loop's
// heartbeat advances (WatchdogPinger), so a stuck loop lets systemd's watchdog fire.

#include <cstdint>
#include <string>

namespace wbcd {

void NotifyReady(const std::string& status);
void NotifyStopping();
void NotifyStatus(const std::string& status);
void NotifyWatchdog();

/// Half the watchdog interval systemd asked for (WATCHDOG_USEC), or 0 without a watchdog [us].
std::int64_t WatchdogPingIntervalUs();

/// Sends WATCHDOG=1 when the heartbeat moved since the last ping and the ping interval is up.
class WatchdogPinger {
 public:
  explicit WatchdogPinger(std::int64_t interval_us) : interval_us_(interval_us) {}
  /// Returns true if it pinged.
  bool Update(std::uint64_t heartbeat, std::int64_t now_us);
  std::int64_t pings() const { return pings_; }

 private:
  std::int64_t interval_us_;
  std::uint64_t last_heartbeat_ = 0;
  std::int64_t last_ping_us_ = 0;
  std::int64_t pings_ = 0;
};

}  // namespace wbcd
