// The lock-free primitives under two threads: millions of items, a payload whose checksum
// exposes any torn copy, and the accounting identities that the daemon reports
// (ring: popped + dropped == pushed; mailbox: fresh reads + overwritten == written).
// Run under ThreadSanitizer by scripts/test-sanitizers, which also catches data races that the
// checksums could miss.
//
// Item counts: WBCD_STRESS_ITEMS overrides; the default is smaller under the sanitizers, whose
// instrumentation slows every atomic operation by an order of magnitude.

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>

#include "daemon/rt/latest_mailbox.h"
#include "daemon/rt/spsc_ring.h"

namespace {

#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
constexpr std::uint64_t kDefaultItems = 1'000'000;
#else
constexpr std::uint64_t kDefaultItems = 3'000'000;
#endif

std::uint64_t Items() {
  const char* env = std::getenv("WBCD_STRESS_ITEMS");
  return env != nullptr ? std::strtoull(env, nullptr, 10) : kDefaultItems;
}

// splitmix64: a cheap bijective mix, so that every word of a payload differs with its sequence
// number and a copy mixing two payloads fails the checksum.
constexpr std::uint64_t Mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// 128 bytes: two cache lines, so that a torn copy is likely to be visible if it can happen.
struct Payload {
  std::uint64_t seq = 0;
  std::array<std::uint64_t, 14> data{};
  std::uint64_t checksum = 0;

  static Payload Make(std::uint64_t seq) {
    Payload p;
    p.seq = seq;
    std::uint64_t sum = Mix(seq);
    for (std::size_t k = 0; k < p.data.size(); ++k) {
      p.data[k] = Mix(seq * 31 + k);
      sum ^= p.data[k] + k;
    }
    p.checksum = sum;
    return p;
  }
  bool Valid() const {
    std::uint64_t sum = Mix(seq);
    for (std::size_t k = 0; k < data.size(); ++k) {
      if (data[k] != Mix(seq * 31 + k)) return false;
      sum ^= data[k] + k;
    }
    return sum == checksum;
  }
};

// The second thread signals that it runs before the first one starts: thread start-up is slow
// (much slower under ThreadSanitizer), and a producer that finished before the consumer began
// would test nothing concurrent.
class StartLine {
 public:
  void Arrive() { ready_.store(true, std::memory_order_release); }
  void Wait() const {
    while (!ready_.load(std::memory_order_acquire)) std::this_thread::yield();
  }

 private:
  std::atomic<bool> ready_{false};
};

// A paced producer yields every kPace items. When the two threads share one core (a loaded
// machine: the CI and development VMs have two cores for several jobs), an unpaced producer
// pushes everything within a few time slices and the consumer sees almost nothing; pacing keeps
// them interleaved. The tiny-ring test stays unpaced for maximal contention on two free cores.
constexpr std::uint64_t kPace = 4096;

struct Report {
  std::uint64_t received = 0;
  std::uint64_t out_of_order = 0;  // not strictly after the previous one: reordered or duplicate
  std::uint64_t torn = 0;          // checksum mismatch
  std::uint64_t last_seq = 0;
};

void Check(const Payload& p, Report* r) {
  ++r->received;
  if (!p.Valid()) ++r->torn;
  if (r->received > 1 && p.seq <= r->last_seq) ++r->out_of_order;
  r->last_seq = p.seq;
}

template <std::size_t N>
void RingStress(std::uint64_t items, bool slow_consumer, bool paced) {
  auto ring = std::make_unique<wbcd::rt::SpscRing<Payload, N>>();
  std::atomic<bool> done{false};
  Report report;
  StartLine start;
  std::thread consumer([&] {
    start.Arrive();
    Payload p;
    std::uint64_t spins = 0;
    for (;;) {
      if (ring->TryPop(&p)) {
        Check(p, &report);
        // A consumer that sometimes dawdles, so that the producer laps it and drops.
        if (slow_consumer && (report.received % 1024) == 0) {
          for (int k = 0; k < 20000; ++k) spins += static_cast<std::uint64_t>(k) ^ spins;
        }
      } else if (done.load(std::memory_order_acquire)) {
        // Every push happened before `done`: one last drain sees them all.
        while (ring->TryPop(&p)) Check(p, &report);
        break;
      } else {
        std::this_thread::yield();  // empty: let a producer sharing this core run
      }
    }
    static_cast<void>(spins);
  });
  start.Wait();
  for (std::uint64_t i = 1; i <= items; ++i) {
    ring->TryPush(Payload::Make(i));
    if (paced && (i % kPace) == 0) std::this_thread::yield();
  }
  done.store(true, std::memory_order_release);
  consumer.join();

  EXPECT_EQ(report.torn, 0u);
  EXPECT_EQ(report.out_of_order, 0u);
  EXPECT_EQ(ring->pushed(), items);
  EXPECT_EQ(report.received, ring->popped());
  EXPECT_EQ(report.received + ring->dropped(), items);
  EXPECT_EQ(report.last_seq, items);  // the newest item is never dropped
  ::testing::Test::RecordProperty("received", std::to_string(report.received));
  ::testing::Test::RecordProperty("dropped", std::to_string(ring->dropped()));
  std::printf("ring N=%zu: pushed %llu, received %llu, dropped %llu\n", N,
              static_cast<unsigned long long>(items),
              static_cast<unsigned long long>(report.received),
              static_cast<unsigned long long>(ring->dropped()));
}

TEST(SpscRingStress, SmallRingSlowConsumerDropsOldestOnly) {
  RingStress<64>(Items(), /*slow_consumer=*/true, /*paced=*/true);
}

TEST(SpscRingStress, LargeRingFastConsumer) {
  RingStress<4096>(Items(), /*slow_consumer=*/false, /*paced=*/true);
}

TEST(SpscRingStress, TinyRingMaximalContention) {
  RingStress<2>(Items(), /*slow_consumer=*/false, /*paced=*/false);
}

TEST(LatestMailboxStress, LatestValueWinsWithoutTornReads) {
  const std::uint64_t items = Items();
  wbcd::rt::LatestMailbox<Payload> box;
  std::atomic<bool> done{false};
  Report report;
  StartLine start;
  std::thread reader([&] {
    start.Arrive();
    Payload p;
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);
      if (box.ReadLatest(&p)) Check(p, &report);
      if (finished) {
        // The last Write happened before `done`: the read above saw it, or nothing was new.
        if (box.ReadLatest(&p)) Check(p, &report);
        break;
      }
    }
  });
  start.Wait();
  for (std::uint64_t i = 1; i <= items; ++i) {
    box.Write(Payload::Make(i));
    if ((i % kPace) == 0) std::this_thread::yield();
  }
  done.store(true, std::memory_order_release);
  reader.join();

  EXPECT_EQ(report.torn, 0u);
  EXPECT_EQ(report.out_of_order, 0u);
  EXPECT_EQ(box.written(), items);
  EXPECT_EQ(report.received + box.overwritten(), items);
  EXPECT_EQ(report.last_seq, items);
  std::printf("mailbox: written %llu, read %llu, overwritten %llu\n",
              static_cast<unsigned long long>(items),
              static_cast<unsigned long long>(report.received),
              static_cast<unsigned long long>(box.overwritten()));
}

}  // namespace
