#pragma once
// Tracked: a value type that counts its constructions, destructions and copies, and detects use
// of a destroyed object (after rigtorp/SPSCQueue's TestType idea, written anew for gtest).
//
// Every live object carries kAlive in `state_`; the destructor overwrites it with kDead. A copy
// from or into an object that is not alive (a destroyed slot, or raw storage never constructed)
// is counted in Counters::errors, so a primitive that reads a slot after its destruction, or
// assigns into storage it never constructed, fails the test instead of silently passing.
// The counters are atomics because the stress tests copy from two threads.

#include <atomic>
#include <cstdint>

namespace wbcd::test {

class Tracked {
 public:
  struct Counters {
    std::atomic<std::int64_t> constructed{0};  // every constructor, copies included
    std::atomic<std::int64_t> destroyed{0};
    std::atomic<std::int64_t> copies{0};  // copy constructions and copy assignments
    std::atomic<std::int64_t> errors{0};  // use of an object that is not alive
    std::int64_t live() const { return constructed.load() - destroyed.load(); }
    void Reset() {
      constructed = 0;
      destroyed = 0;
      copies = 0;
      errors = 0;
    }
  };

  static Counters& counters() {
    static Counters c;
    return c;
  }

  Tracked() { counters().constructed.fetch_add(1, std::memory_order_relaxed); }
  explicit Tracked(std::int64_t value) : value_(value) {
    counters().constructed.fetch_add(1, std::memory_order_relaxed);
  }
  Tracked(const Tracked& other) : value_(other.value_) {
    if (!other.alive()) counters().errors.fetch_add(1, std::memory_order_relaxed);
    counters().constructed.fetch_add(1, std::memory_order_relaxed);
    counters().copies.fetch_add(1, std::memory_order_relaxed);
  }
  Tracked& operator=(const Tracked& other) {
    if (!alive() || !other.alive()) counters().errors.fetch_add(1, std::memory_order_relaxed);
    value_ = other.value_;
    counters().copies.fetch_add(1, std::memory_order_relaxed);
    return *this;
  }
  ~Tracked() {
    if (!alive()) counters().errors.fetch_add(1, std::memory_order_relaxed);  // double destroy
    state_ = kDead;
    counters().destroyed.fetch_add(1, std::memory_order_relaxed);
  }

  std::int64_t value() const { return value_; }
  bool alive() const { return state_ == kAlive; }

 private:
  static constexpr std::uint64_t kAlive = 0xA11FE0A11FE0A11Full;
  static constexpr std::uint64_t kDead = 0xDEADDEADDEADDEADull;

  // volatile: a canary, not a synchronisation flag. Without it GCC's -flifetime-dse may delete
  // the destructor's store as dead (the object's lifetime ends right after).
  volatile std::uint64_t state_ = kAlive;
  std::int64_t value_ = 0;
};

}  // namespace wbcd::test
