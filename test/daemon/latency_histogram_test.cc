// LatencyHistogram: percentiles at bin resolution, the overflow bin, negative latencies as 0,
// and Add allocation-free.

#include "daemon/latency_histogram.h"

#include <gtest/gtest.h>

#include <memory>

#include "test/support/no_alloc_guard.h"

namespace {

using wbcd::LatencyHistogram;

TEST(LatencyHistogram, PercentilesOfAKnownDistribution) {
  auto h = std::make_unique<LatencyHistogram>();
  EXPECT_EQ(h->Percentile(0.5), 0.0);  // empty
  // 1..100 us, one sample each: p50 = 50, p99 = 99, max = 100.
  for (int us = 1; us <= 100; ++us) h->Add(us + 0.4);
  EXPECT_EQ(h->count(), 100);
  EXPECT_EQ(h->Percentile(0.5), 50.0);
  EXPECT_EQ(h->Percentile(0.99), 99.0);
  EXPECT_EQ(h->Percentile(1.0), 100.0);
  EXPECT_DOUBLE_EQ(h->max_us(), 100.4);
}

TEST(LatencyHistogram, OverflowAndEarlyWakeUps) {
  auto h = std::make_unique<LatencyHistogram>();
  h->Add(-3.0);  // woke before the deadline: 0
  h->Add(1e6);   // 1 s: the overflow bin
  EXPECT_EQ(h->Percentile(0.5), 0.0);
  EXPECT_EQ(h->Percentile(1.0), static_cast<double>(LatencyHistogram::kMaxUs));
  EXPECT_DOUBLE_EQ(h->max_us(), 1e6);
}

TEST(LatencyHistogram, AddAllocatesNothing) {
  auto h = std::make_unique<LatencyHistogram>();
  wbcd::test::NoAllocGuard guard;
  for (int i = 0; i < 10000; ++i) h->Add(i % 700);
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
