#pragma once
// The time the HAL's protocol timers run on (heartbeat consumers, SDO and start-up timeouts,
// the fault-reset window): CLOCK_MONOTONIC on the robot, a manual clock in the tests that run
// the CAN nodes and the master in one thread. There, a preempted test process would otherwise
// see its own nodes fall silent: both sides stop together, but the wall clock does not.

#include <time.h>

#include <cstdint>

namespace hal {

/// CLOCK_MONOTONIC [us]. clock_gettime is served by the vDSO: no system call, no allocation.
inline std::int64_t MonotonicUs() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000 + t.tv_nsec / 1000;
}

/// A source of monotonic time [us]. NowUs is called on the tick: it must not block or allocate.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t NowUs() const noexcept = 0;
};

/// CLOCK_MONOTONIC.
class MonotonicClock final : public Clock {
 public:
  std::int64_t NowUs() const noexcept override { return MonotonicUs(); }
};

/// The process's CLOCK_MONOTONIC clock (what a component uses when it is given none).
inline const Clock& SystemClock() noexcept {
  static const MonotonicClock clock;
  return clock;
}

/// Time that moves only when told to. Not thread-safe: one thread owns it.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(std::int64_t start_us = 1'000'000) : now_us_(start_us) {}
  std::int64_t NowUs() const noexcept override { return now_us_; }
  void Advance(std::int64_t us) noexcept { now_us_ += us; }

 private:
  std::int64_t now_us_;
};

}  // namespace hal
