// LatestMailbox: single-threaded semantics, object lifetimes, and no allocation after
// construction. The two-thread test is in rt_stress_test.cc.

#include "daemon/rt/latest_mailbox.h"

#include <gtest/gtest.h>

#include <array>
#include <utility>

#include "test/daemon/lifetime_tracker.h"
#include "test/support/no_alloc_guard.h"

namespace {

using wbcd::rt::LatestMailbox;
using wbcd::test::Tracked;

// The RT side calls these in the tick: they must be noexcept (docs/architecture.md, "Code
// conventions").
static_assert(noexcept(std::declval<LatestMailbox<int>&>().Write(1)));
static_assert(noexcept(std::declval<LatestMailbox<int>&>().ReadLatest(nullptr)));

TEST(LatestMailbox, NothingToReadBeforeTheFirstWrite) {
  LatestMailbox<int> box;
  int out = 42;
  EXPECT_FALSE(box.ReadLatest(&out));
  EXPECT_EQ(out, 42);  // untouched
  EXPECT_EQ(box.written(), 0u);
  EXPECT_EQ(box.overwritten(), 0u);
}

TEST(LatestMailbox, EachValueIsReadOnce) {
  LatestMailbox<int> box;
  int out = 0;
  box.Write(7);
  EXPECT_TRUE(box.ReadLatest(&out));
  EXPECT_EQ(out, 7);
  out = -1;
  EXPECT_FALSE(box.ReadLatest(&out));
  EXPECT_EQ(out, -1);
  box.Write(8);
  EXPECT_TRUE(box.ReadLatest(&out));
  EXPECT_EQ(out, 8);
  EXPECT_EQ(box.overwritten(), 0u);
}

TEST(LatestMailbox, TheLatestWinsAndOverwritesAreCounted) {
  LatestMailbox<int> box;
  for (int i = 1; i <= 5; ++i) box.Write(i);
  int out = 0;
  EXPECT_TRUE(box.ReadLatest(&out));
  EXPECT_EQ(out, 5);
  EXPECT_EQ(box.written(), 5u);
  EXPECT_EQ(box.overwritten(), 4u);
  EXPECT_FALSE(box.ReadLatest(&out));
}

// Every interleaving of writes and reads over many rounds (all three slots take every role):
// the reader gets the newest value whenever one is new, and reads + overwritten == written.
TEST(LatestMailbox, RotatesThroughAllSlots) {
  LatestMailbox<std::array<int, 3>> box;
  int next = 0;
  int newest = -1;
  std::uint64_t reads = 0;
  for (int round = 0; round < 300; ++round) {
    const int writes = round % 4;  // 0..3 writes, then one read
    for (int w = 0; w < writes; ++w) {
      box.Write({next, next + 1, next + 2});
      newest = next++;
    }
    std::array<int, 3> out{-9, -9, -9};
    const bool fresh = box.ReadLatest(&out);
    EXPECT_EQ(fresh, writes > 0) << "round " << round;
    if (fresh) {
      ++reads;
      EXPECT_EQ(out, (std::array<int, 3>{newest, newest + 1, newest + 2}));
    }
  }
  EXPECT_EQ(reads + box.overwritten(), box.written());
}

TEST(LatestMailbox, ThreeSlotsLiveAsLongAsTheMailboxAndNoDestroyedSlotIsUsed) {
  Tracked::counters().Reset();
  {
    const Tracked prototype(0);
    LatestMailbox<Tracked> box(prototype);
    EXPECT_EQ(Tracked::counters().live(), 1 + 3);  // the prototype and three slots
    Tracked out;
    for (int i = 1; i <= 100; ++i) {
      box.Write(Tracked(i));
      if (i % 3 == 0) {
        ASSERT_TRUE(box.ReadLatest(&out));
        EXPECT_EQ(out.value(), i);
      }
    }
    // Write and ReadLatest copy by assignment into existing slots: no object is created.
    EXPECT_EQ(Tracked::counters().live(), 1 + 3 + 1);
  }
  EXPECT_EQ(Tracked::counters().live(), 0);
  EXPECT_EQ(Tracked::counters().errors.load(), 0);
}

TEST(LatestMailbox, NoAllocationAfterConstruction) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "allocations cannot be counted";
  LatestMailbox<std::array<double, 64>> box;
  std::array<double, 64> value{};
  std::array<double, 64> out{};
  wbcd::test::NoAllocGuard guard;
  for (int i = 0; i < 10000; ++i) {
    value[0] = i;
    box.Write(value);
    if (i % 2 == 0) {
      ASSERT_TRUE(box.ReadLatest(&out));
      ASSERT_EQ(out[0], i);
    }
  }
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
