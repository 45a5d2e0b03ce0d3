#pragma once
// RejectionLog: the journal's account of rejected LCM messages on one channel, at a bounded
// rate. A flood of bad messages (a fuzzer, a misconfigured tool, an attacker on the host) must
// not flood the journal or slow the LCM thread: each rejection is counted, and at most one line a
// second says how many there were since the last line and what the latest was.

#include <cstdint>
#include <cstdio>
#include <string>

namespace wbcd {

class RejectionLog {
 public:
  /// \param channel  the LCM channel, for the line
  /// \param what     what travels on it ("reference", "command")
  RejectionLog(std::string channel, std::string what)
      : channel_(std::move(channel)), what_(std::move(what)) {}

  /// One rejection at `now_us`, because of `reason` (printable text).
  void Note(std::int64_t now_us, const std::string& reason) {
    ++pending_;
    latest_ = reason;
    Flush(now_us);
  }
  /// Prints the pending line if its time has come.
  void Flush(std::int64_t now_us) {
    if (pending_ == 0 || now_us < next_us_) return;
    std::fprintf(stderr, "wbcd: lcm: %s: %lld %s message%s rejected (latest: %s)\n",
                 channel_.c_str(), static_cast<long long>(pending_), what_.c_str(),
                 pending_ == 1 ? "" : "s", latest_.c_str());
    pending_ = 0;
    next_us_ = now_us + kIntervalUs;
  }

  /// Shortest time between two lines [us].
  static constexpr std::int64_t kIntervalUs = 1'000'000;

 private:
  std::string channel_;
  std::string what_;
  std::int64_t pending_ = 0;
  std::string latest_;
  std::int64_t next_us_ = 0;
};

}  // namespace wbcd
