#pragma once
// LatestMailbox<T>: hands the newest value from one writer thread to one reader thread.
//
// The daemon's LCM thread writes validated references and commands; the RT thread reads the
// latest one at the start of each tick. Semantics:
//   - latest value wins: a value the reader has not read yet is replaced by the next Write and
//     counted in overwritten();
//   - both sides are wait-free: Write and ReadLatest are a copy plus one atomic exchange, they
//     never block, spin or retry, and neither allocates;
//   - no torn reads: the reader only ever copies out of a buffer that the writer cannot touch.
//
// Design: a triple buffer. Three slots; at any time the writer owns one (back_), the reader owns
// one (front_), and the third is the "middle", whose index sits in the atomic middle_ together
// with a fresh bit. Ownership moves only through atomic exchanges of middle_, so each slot has a
// single owner at a time and the slot copies themselves need no synchronisation.
//
//   Write(v):      slot[back_] = v;  old = middle_.exchange(back_ | kFresh);  back_ = old.index
//   ReadLatest(p): if middle_ not fresh: return false;
//                  old = middle_.exchange(front_);  front_ = old.index;  *p = slot[front_]
//
// Memory ordering: both exchanges are acq_rel.
//   - release in Write publishes the copy into slot[back_] to the reader's exchange (acquire)
//     that takes that slot;
//   - release in ReadLatest publishes "the reader is done with its old front slot" (its last
//     copy out of it happened before) to the writer's exchange (acquire) that gets that slot back
//     as its new back slot and will overwrite it;
//   - the reader's first check of the fresh bit is a relaxed load: it only avoids the exchange
//     when nothing is new; the exchange decides. A value written just after the check is seen by
//     the next ReadLatest.
//   - overwritten_ and written_ have a single writer (the writer thread) and are only statistics:
//     relaxed loads and stores, no read-modify-write (no locked instruction on the hot path).
//
// Requirements on T: copy-assignable; the slots are built at construction as copies of a
// prototype, so a T with dynamic members (Eigen::VectorXd) can be sized once there: its copy
// assignment then does not allocate. T's copy assignment must not throw (an exception in the RT
// thread would be fatal anyway: the methods are noexcept).

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

#include "daemon/rt/cache_line.h"

namespace wbcd::rt {

template <typename T>
class LatestMailbox {
  static_assert(std::is_copy_assignable_v<T>,
                "LatestMailbox<T> copies values: T must be copy-assignable");
  static_assert(std::is_copy_constructible_v<T>, "the slots are copies of a prototype");
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free);
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

 public:
  /// Builds the three slots as copies of `prototype` (the only allocation, if any). Nothing is
  /// readable until the first Write.
  explicit LatestMailbox(const T& prototype = T())
      : slots_{Slot{prototype}, Slot{prototype}, Slot{prototype}} {}

  LatestMailbox(const LatestMailbox&) = delete;
  LatestMailbox& operator=(const LatestMailbox&) = delete;

  /// Writer thread only. Publishes a copy of `value`; a value not yet read is replaced and
  /// counted in overwritten().
  void Write(const T& value) noexcept {
    slots_[back_].value = value;
    const std::uint32_t old = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = old & kIndexMask;
    if ((old & kFresh) != 0) {
      overwritten_.store(overwritten_.load(std::memory_order_relaxed) + 1,
                         std::memory_order_relaxed);
    }
    written_.store(written_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }

  /// Reader thread only. If a value arrived since the last successful call, copies the newest
  /// into `*out` and returns true; otherwise returns false and leaves `*out` untouched (the
  /// caller keeps using what it has).
  [[nodiscard]] bool ReadLatest(T* out) noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint32_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndexMask;
    *out = slots_[front_].value;
    return true;
  }

  /// Values written so far (any thread; a statistic, may lag by a few writes).
  std::uint64_t written() const noexcept { return written_.load(std::memory_order_relaxed); }

  /// Values replaced before the reader read them (any thread; a statistic).
  std::uint64_t overwritten() const noexcept {
    return overwritten_.load(std::memory_order_relaxed);
  }

 private:
  static constexpr std::uint32_t kIndexMask = 0x3;
  static constexpr std::uint32_t kFresh = 0x4;  // the middle slot holds an unread value

  // One slot per cache line: the writer copies into its slot while the reader copies out of
  // another.
  struct alignas(kCacheLineBytes) Slot {
    T value;
  };

  std::array<Slot, 3> slots_;
  // Initially the writer owns slot 0, the middle is slot 1 (not fresh), the reader owns slot 2.
  alignas(kCacheLineBytes) std::atomic<std::uint32_t> middle_{1};
  alignas(kCacheLineBytes) std::uint32_t back_ = 0;   // writer's own
  std::atomic<std::uint64_t> written_{0};             // written by the writer only
  std::atomic<std::uint64_t> overwritten_{0};         // written by the writer only
  alignas(kCacheLineBytes) std::uint32_t front_ = 2;  // reader's own
};

}  // namespace wbcd::rt
