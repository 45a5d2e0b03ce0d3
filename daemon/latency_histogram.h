#pragma once
// LatencyHistogram: the distribution of the RT loop's wake-up latency (the time from a tick's
// scheduled deadline to the moment the thread runs), the figure cyclictest reports, so that the
// two can be compared on the same machine in the same run (docs/daemon.md, "The tick and its
// timing"). Fixed 1 us bins up to
// kMaxUs and one overflow bin: Add is O(1), allocation-free and lock-free (the RT thread is the
// only writer; read it after that thread has stopped).

#include <algorithm>
#include <array>
#include <cstdint>

namespace wbcd {

class LatencyHistogram {
 public:
  static constexpr int kMaxUs = 20000;  ///< latencies beyond go to the overflow bin [us]

  /// Records one latency [us]; negative values (early wake-ups) count as 0.
  void Add(double latency_us) noexcept {
    const double clamped = std::max(latency_us, 0.0);
    const int bin = clamped >= kMaxUs ? kMaxUs : static_cast<int>(clamped);
    ++bins_[static_cast<std::size_t>(bin)];
    ++count_;
    max_us_ = std::max(max_us_, clamped);
  }

  std::int64_t count() const noexcept { return count_; }
  double max_us() const noexcept { return max_us_; }

  /// The smallest latency L [us, bin resolution] with at least fraction p of the samples <= L;
  /// 0 without samples.
  double Percentile(double p) const noexcept {
    if (count_ == 0) return 0.0;
    const auto needed = static_cast<std::int64_t>(std::max(1.0, p * static_cast<double>(count_)));
    std::int64_t seen = 0;
    for (std::size_t b = 0; b < bins_.size(); ++b) {
      seen += bins_[b];
      if (seen >= needed) return static_cast<double>(b);
    }
    return max_us_;
  }

 private:
  std::array<std::int64_t, kMaxUs + 1> bins_{};
  std::int64_t count_ = 0;
  double max_us_ = 0.0;
};

}  // namespace wbcd
