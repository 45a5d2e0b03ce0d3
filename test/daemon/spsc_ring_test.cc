// SpscRing: FIFO order, drop-oldest with its counter, object lifetimes, and no allocation after
// construction. The two-thread test is in rt_stress_test.cc.

#include "daemon/rt/spsc_ring.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>
#include <utility>

#include "test/daemon/lifetime_tracker.h"
#include "test/support/no_alloc_guard.h"

namespace {

using wbcd::rt::SpscRing;
using wbcd::test::Tracked;

// The RT side calls these in the tick: they must be noexcept (docs/architecture.md, "Code
// conventions").
static_assert(noexcept(std::declval<SpscRing<int, 4>&>().TryPush(1)));
static_assert(noexcept(std::declval<SpscRing<int, 4>&>().TryPop(nullptr)));
static_assert(SpscRing<int, 16>::capacity() == 16);

TEST(SpscRing, EmptyPopLeavesTheOutputAlone) {
  SpscRing<int, 4> ring;
  int out = 42;
  EXPECT_FALSE(ring.TryPop(&out));
  EXPECT_EQ(out, 42);
  EXPECT_EQ(ring.pushed(), 0u);
  EXPECT_EQ(ring.popped(), 0u);
  EXPECT_EQ(ring.dropped(), 0u);
}

TEST(SpscRing, FirstInFirstOut) {
  SpscRing<int, 8> ring;
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(ring.TryPush(i));
  int out = -1;
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(ring.TryPop(&out));
    EXPECT_EQ(out, i);
  }
  EXPECT_FALSE(ring.TryPop(&out));
}

TEST(SpscRing, HoldsExactlyCapacityItems) {
  SpscRing<int, 4> ring;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.TryPush(i)) << i;
  EXPECT_EQ(ring.dropped(), 0u);
  int out = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.TryPop(&out));
    EXPECT_EQ(out, i);
  }
}

TEST(SpscRing, AFullRingDropsTheOldestAndCountsIt) {
  SpscRing<int, 4> ring;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.TryPush(i));
  EXPECT_FALSE(ring.TryPush(4));  // stored, item 0 dropped
  EXPECT_FALSE(ring.TryPush(5));  // stored, item 1 dropped
  EXPECT_EQ(ring.dropped(), 2u);
  int out = -1;
  for (int expected : {2, 3, 4, 5}) {
    ASSERT_TRUE(ring.TryPop(&out));
    EXPECT_EQ(out, expected);
  }
  EXPECT_FALSE(ring.TryPop(&out));
  EXPECT_EQ(ring.pushed(), ring.popped() + ring.dropped());
}

// The producer laps the consumer many times over: the consumer resumes with the oldest item
// still there, and nothing is lost without being counted.
TEST(SpscRing, LappedManyTimesTheConsumerGetsTheNewestCapacityItems) {
  SpscRing<int, 8> ring;
  for (int i = 0; i < 1000; ++i) ring.TryPush(i);
  int out = -1;
  for (int expected = 992; expected < 1000; ++expected) {
    ASSERT_TRUE(ring.TryPop(&out));
    EXPECT_EQ(out, expected);
  }
  EXPECT_FALSE(ring.TryPop(&out));
  EXPECT_EQ(ring.dropped(), 992u);
  EXPECT_EQ(ring.pushed(), ring.popped() + ring.dropped());
}

// Interleaved pushes and pops of varying burst sizes, wrapping the ring often; checked against
// a simple model: the ring holds the last min(N, unread) items in order.
TEST(SpscRing, InterleavedBurstsMatchAModel) {
  constexpr std::size_t kN = 4;
  SpscRing<std::int64_t, kN> ring;
  std::int64_t next = 0;      // next value to push
  std::int64_t expected = 0;  // next value the consumer should get
  for (int round = 0; round < 500; ++round) {
    const int pushes = (round * 3) % 7;  // 0..6
    const int pops = (round * 5) % 4;    // 0..3
    for (int k = 0; k < pushes; ++k) ring.TryPush(next++);
    expected = std::max<std::int64_t>(expected, next - static_cast<std::int64_t>(kN));
    for (int k = 0; k < pops; ++k) {
      std::int64_t out = -1;
      if (expected == next) {
        EXPECT_FALSE(ring.TryPop(&out));
        break;
      }
      ASSERT_TRUE(ring.TryPop(&out));
      EXPECT_EQ(out, expected) << "round " << round;
      ++expected;
    }
  }
  std::int64_t out = -1;
  while (ring.TryPop(&out)) {
  }
  EXPECT_EQ(ring.pushed(), ring.popped() + ring.dropped());
}

TEST(SpscRing, CapacityPlusTwoBuffersLiveAsLongAsTheRingAndNoDestroyedSlotIsUsed) {
  Tracked::counters().Reset();
  {
    const Tracked prototype(0);
    auto ring = std::make_unique<SpscRing<Tracked, 16>>(prototype);
    EXPECT_EQ(Tracked::counters().live(), 1 + 16 + 2);
    Tracked out;
    const std::int64_t copies_before = Tracked::counters().copies.load();
    for (int i = 0; i < 100; ++i) {
      ring->TryPush(Tracked(i));  // one temporary, one copy assignment
      if (i % 3 == 0) {
        ASSERT_TRUE(ring->TryPop(&out));
      }
    }
    while (ring->TryPop(&out)) {
    }
    EXPECT_EQ(out.value(), 99);
    // One copy per push and one per pop, nothing else (no hidden temporaries in the ring).
    EXPECT_EQ(Tracked::counters().copies.load() - copies_before,
              static_cast<std::int64_t>(ring->pushed() + ring->popped()));
    EXPECT_EQ(Tracked::counters().live(), 1 + 16 + 2 + 1);
  }
  EXPECT_EQ(Tracked::counters().live(), 0);
  EXPECT_EQ(Tracked::counters().errors.load(), 0);
}

TEST(SpscRing, NoAllocationAfterConstruction) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "allocations cannot be counted";
  auto ring = std::make_unique<SpscRing<std::array<double, 64>, 64>>();
  std::array<double, 64> value{};
  std::array<double, 64> out{};
  wbcd::test::NoAllocGuard guard;
  for (int i = 0; i < 10000; ++i) {
    value[0] = i;
    ring->TryPush(value);
    if (i % 3 == 0) {
      ASSERT_TRUE(ring->TryPop(&out));
    }
  }
  while (ring->TryPop(&out)) {
  }
  EXPECT_EQ(guard.count(), 0);
  EXPECT_EQ(out[0], 9999);
}

}  // namespace
