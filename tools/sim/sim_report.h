#pragma once
// Outputs of wbcd-sim: DIR/timeseries.csv (one row per tick), DIR/summary.json and the gnuplot
// figures (DIR/*.png, skipped with a warning when gnuplot is not installed).

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "sim_backend/closed_loop.h"

namespace wbcd::sim {

/// Base tilt [rad] or base height [m] beyond which the robot counts as fallen.
inline constexpr double kFallTiltRad = 0.5;
inline constexpr double kFallBaseHeightM = 0.25;

class SimReport {
 public:
  /// Creates `dir` if needed and opens timeseries.csv. Throws wbc::ConfigError.
  explicit SimReport(const std::string& dir);
  ~SimReport();
  SimReport(const SimReport&) = delete;
  SimReport& operator=(const SimReport&) = delete;

  /// Appends one row and accumulates the summary.
  void Add(const TickRecord& r);
  /// Whether the last record counts as a fall.
  bool fell() const { return fell_; }

  /// Closes the CSV, writes summary.json (with the given run facts) and the plots.
  /// Returns the summary JSON text.
  std::string Finish(double sim_s, double wall_s, std::int64_t torque_clamps,
                     const std::string& scenario);

 private:
  void WritePlots() const;

  std::string dir_;
  std::FILE* csv_ = nullptr;
  std::int64_t n_ = 0;
  double sum_ex2_ = 0.0, sum_ez2_ = 0.0, sum_wheel2_ = 0.0, sum_ee2_ = 0.0;
  double com_max_err_ = 0.0, pitch_max_ = 0.0, tilt_max_ = 0.0;
  std::int64_t qp_failures_ = 0, controller_failures_ = 0, contact_lost_ticks_ = 0;
  int qp_iterations_max_ = 0;
  bool fell_ = false;
  std::vector<double> tick_us_;
  double tick_sum_s_ = 0.0;
};

}  // namespace wbcd::sim
