#pragma once
// SpscRing<T, N>: a fixed-capacity FIFO from one producer thread to one consumer thread that
// never blocks the producer: when the ring is full, a push replaces the OLDEST unread item and
// counts it in dropped() (state snapshots out of the RT thread; docs/daemon.md, "Lock-free
// primitives").
//
// The RT thread pushes one state snapshot per tick; the LCM thread pops and publishes them. A
// slow LCM thread must cost old snapshots, never the tick. Properties:
//   - TryPush is wait-free: one copy, one atomic exchange, two relaxed stores. It never fails,
//     never waits for the consumer and never touches the consumer's index;
//   - TryPop is lock-free: it retries only when the producer overwrote the item it was about to
//     take, that is only when the producer made progress;
//   - no torn reads and no data race on T: every buffer has exactly one owner at a time (a cell
//     of the ring, the producer, or the consumer), and ownership moves only through atomic
//     operations on the cells. T is copied only by its owner;
//   - no allocation after construction, no lock; pushed() == popped() + dropped() + the items
//     still in the ring, at any quiescent point.
//
// Design. N cells (a power of two), each a 64-bit atomic word holding
//   [ item number (47 bits) | full bit | buffer index (16 bits) ],
// and N + 2 buffers of T: one per cell, one spare owned by the producer, one owned by the
// consumer. Item i goes to cell i % N.
//
//   TryPush(v):  buf[spare_] = v
//                old = cell[i % N].exchange({i, full, spare_})      // acq_rel
//                spare_ = old.buffer                                 // the producer owns it now
//                if old.full: ++dropped_   // item i - N was never taken: dropped, counted once
//                head_ = i + 1                                       // release
//   TryPop(out): t = the next item number the consumer wants;  h = head_      // acquire
//                if t == h: empty.  if h - t > N: t = h - N (items before were overwritten)
//                c = cell[t % N]                                               // relaxed
//                if c is {t, full}: CAS(c -> {t, empty, mine_}) // acq_rel; on success
//                     mine_ = c.buffer; *out = buf[mine_]; t = t + 1; done
//                otherwise item t was overwritten (the producer counted it): t = t + 1, retry
//
// The consumer takes a buffer by swapping its own (already read) buffer into the cell; the
// producer gets back whatever the cell held: a buffer the consumer has finished with (not full)
// or the buffer of the oldest item (full: a drop). Either way the producer ends with a free
// spare, and an item is either taken by the consumer's CAS or dropped by the producer's
// exchange, never both: the two are read-modify-writes of the same word, and the CAS succeeds
// only against the exact word the producer wrote for item t.
//
// Memory ordering of every atomic:
//   - cell exchange in TryPush, acq_rel. Release: publishes the copy into buf[spare_] to the
//     consumer's CAS that takes this word (acquire). Acquire: when the word was put there by the
//     consumer's CAS (release), the consumer's copy out of that buffer, done in its previous
//     TryPop, happens before the producer's next copy into it.
//   - cell CAS in TryPop, acq_rel on success (the mirror image of the above), relaxed on failure
//     (nothing is taken, nothing is read). compare_exchange_strong, not _weak: a spurious
//     failure would make the consumer skip item t as overwritten although the producer never
//     counted it, breaking pushed == popped + dropped.
//   - cell load in TryPop, relaxed: it only supplies the CAS's expected value. It cannot see a
//     word older than item t's: the acquire load of head_ (>= t + 1) happens after the exchange
//     that wrote item t, and coherence forbids reading an earlier value of the same atomic. It
//     may see a newer word (a later item): that is detected and handled as an overwrite.
//   - head_: stored with release after the exchange, loaded with acquire by the consumer, so
//     that "head_ > t" implies item t's word is visible (the argument above). Relaxed for the
//     producer's own reload and for statistics.
//   - tail_, dropped_, popped_: single-writer statistics, relaxed loads and stores, no
//     read-modify-write (the producer executes no locked increment for dropped_).
//
// Limits: item numbers are kept modulo 2^47 in the cells (4 400 years at 1 kHz); N + 2 <= 2^16.
// Requirements on T: copy-assignable; the buffers are copies of a prototype made at
// construction, so a T with dynamic members (Eigen::VectorXd) is sized once there and its copy
// assignment then does not allocate. T's copy assignment must not throw.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "daemon/rt/cache_line.h"

namespace wbcd::rt {

template <typename T, std::size_t N>
class SpscRing {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "SpscRing capacity N must be a power of two >= 2");
  static_assert(N + 2 <= (std::size_t{1} << 16), "buffer indices are 16 bits in a cell");
  static_assert(std::is_copy_assignable_v<T>,
                "SpscRing<T, N> copies values: T must be copy-assignable");
  static_assert(std::is_copy_constructible_v<T>, "the buffers are copies of a prototype");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

 public:
  /// Builds the N + 2 buffers as copies of `prototype` (the only allocation).
  explicit SpscRing(const T& prototype = T()) : buffers_(N + 2, Buffer{prototype}) {
    // Cell k starts holding buffer k, marked not full; the producer's spare is N, the
    // consumer's buffer N + 1.
    for (std::size_t k = 0; k < N; ++k) {
      cells_[k].store(Encode(0, false, static_cast<std::uint32_t>(k)), std::memory_order_relaxed);
    }
  }

  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  static constexpr std::size_t capacity() { return N; }

  /// Producer thread only. Appends a copy of `value`. Always stores it: returns true when there
  /// was room, false when the oldest unread item had to be dropped for it (counted).
  bool TryPush(const T& value) noexcept {
    const std::uint64_t i = head_.load(std::memory_order_relaxed);  // own variable
    buffers_[spare_].value = value;
    const std::uint64_t old =
        cells_[i & kCellMask].exchange(Encode(i, true, spare_), std::memory_order_acq_rel);
    spare_ = BufferOf(old);
    const bool dropped = IsFull(old);
    if (dropped) {
      dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    }
    head_.store(i + 1, std::memory_order_release);
    return !dropped;
  }

  /// Consumer thread only. Moves the oldest item still in the ring into `*out` and returns
  /// true, or returns false when the ring is empty (then `*out` is untouched).
  [[nodiscard]] bool TryPop(T* out) noexcept {
    std::uint64_t t = tail_.load(std::memory_order_relaxed);  // own variable
    for (;;) {
      const std::uint64_t h = head_.load(std::memory_order_acquire);
      if (t == h) {
        tail_.store(t, std::memory_order_relaxed);
        return false;
      }
      if (h - t > N) t = h - N;  // [t, h - N) were overwritten; the producer counted each
      std::atomic<std::uint64_t>& cell = cells_[t & kCellMask];
      std::uint64_t word = cell.load(std::memory_order_relaxed);
      if (IsFull(word) && ItemOf(word) == (t & kItemMask)) {
        if (cell.compare_exchange_strong(word, Encode(t, false, mine_), std::memory_order_acq_rel,
                                         std::memory_order_relaxed)) {
          mine_ = BufferOf(word);
          *out = buffers_[mine_].value;
          tail_.store(t + 1, std::memory_order_relaxed);
          popped_.store(popped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
          return true;
        }
      }
      ++t;  // item t was overwritten before we could take it
    }
  }

  /// Items pushed so far (any thread; a statistic).
  std::uint64_t pushed() const noexcept { return head_.load(std::memory_order_relaxed); }
  /// Items popped so far (any thread; a statistic).
  std::uint64_t popped() const noexcept { return popped_.load(std::memory_order_relaxed); }
  /// Items dropped to make room, oldest first (any thread; a statistic).
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint64_t kCellMask = N - 1;
  static constexpr int kItemShift = 17;
  static constexpr std::uint64_t kFullBit = std::uint64_t{1} << 16;
  static constexpr std::uint64_t kBufferMask = kFullBit - 1;
  static constexpr std::uint64_t kItemMask = (std::uint64_t{1} << (64 - kItemShift)) - 1;

  static constexpr std::uint64_t Encode(std::uint64_t item, bool full, std::uint32_t buffer) {
    return ((item & kItemMask) << kItemShift) | (full ? kFullBit : 0) | buffer;
  }
  static constexpr std::uint64_t ItemOf(std::uint64_t word) { return word >> kItemShift; }
  static constexpr bool IsFull(std::uint64_t word) { return (word & kFullBit) != 0; }
  static constexpr std::uint32_t BufferOf(std::uint64_t word) {
    return static_cast<std::uint32_t>(word & kBufferMask);
  }

  struct alignas(kCacheLineBytes) Buffer {
    T value;
  };

  // Sized once in the constructor and never resized: no allocation afterwards.
  std::vector<Buffer> buffers_;
  // Neighbouring cells share cache lines: when the consumer trails the producer closely they
  // contend, which costs the (non-RT) consumer a cache miss, never correctness.
  alignas(kCacheLineBytes) std::atomic<std::uint64_t> cells_[N];

  // Producer side.
  alignas(kCacheLineBytes) std::atomic<std::uint64_t> head_{0};  // items pushed; next item number
  std::uint32_t spare_ = N;                                      // the producer's buffer
  std::atomic<std::uint64_t> dropped_{0};

  // Consumer side.
  alignas(kCacheLineBytes) std::atomic<std::uint64_t> tail_{0};  // next item number wanted
  std::uint32_t mine_ = N + 1;                                   // the consumer's buffer
  std::atomic<std::uint64_t> popped_{0};
};

}  // namespace wbcd::rt
