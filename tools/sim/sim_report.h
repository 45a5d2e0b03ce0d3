#pragma once
// Outputs of wbcd-sim: DIR/timeseries.csv (one row per tick), DIR/summary.json and the gnuplot
// figures of the paper's Fig. 6 (DIR/fig6_*.png, skipped with a warning when gnuplot is not
// installed). The metrics and the columns are listed in docs/simulation.md.

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "planner/end_effector_plan.h"
#include "scenario/closed_loop.h"

namespace wbcd::sim {

/// Base tilt [rad] or base height [m] beyond which the robot counts as fallen.
inline constexpr double kFallTiltRad = 0.5;
inline constexpr double kFallBaseHeightM = 0.25;

/// What the report needs to know about the mission.
struct ReportSetup {
  std::string mission = "drive";
  std::vector<std::string> phase_names = {"drive"};
  /// The plan's contact phase: ee_contact_fraction and wall_contact_fraction are taken over it,
  /// and so are ee_pos_rms_m and ee_rot_rms_rad when the contact was not measured (below; over
  /// the whole run when this is empty too).
  planner::TimeWindow contact_window;
  /// What the plan's contact is with (sim_backend/world_objects.h, ContactObject: kDoor, kWall;
  /// 0 = none). ee_pos_rms_m and ee_rot_rms_rad are taken over the measured contact, from the
  /// first tick the end effector touches it to the last (docs/simulation.md, "Outputs in DIR").
  int contact_object = 0;
  /// The band of normal force in which a wall contact counts [N] (mission wall).
  double wall_force_min_n = 0.0;
  double wall_force_max_n = 0.0;
  /// Judge the run against its mission's targets (summary.json: `targets`, `targets_met`;
  /// docs/simulation.md, "wbcd-sim"). wbcd-sim does; wbcd-log's replays of the daemon, whose
  /// logs carry no door or contact data, do not.
  bool judge_targets = false;
};

/// One target of a mission: `metric` (a summary.json key, `phases.NAME.KEY` for a phase's)
/// compared with `limit` by `op` ("<=", ">=" or "==").
struct MissionTarget {
  const char* metric;
  const char* op;
  double limit;
};

/// The targets of the door and wall missions (docs/simulation.md, "wbcd-sim"; docs/results.md),
/// in the order a failure is reported: the fall and the solver first, then the errors; `fell`
/// is compared as 0/1. Empty for other missions. The real-time factor (>= 3 in docs/results.md)
/// is not among them: it is the host's speed, not the run's, and a lockstep run is
/// deterministic without it.
std::vector<MissionTarget> MissionTargets(const std::string& mission);

/// Sums for the RMS errors over a set of ticks.
struct ErrorSums {
  std::int64_t n = 0;
  double com2 = 0.0, com_x2 = 0.0, com_z2 = 0.0, wheel2 = 0.0, ee_pos2 = 0.0, ee_rot2 = 0.0;
  void Add(const TickRecord& r);
};

/// The end-effector errors of one tick, kept until the run's contact span is known.
struct EeTick {
  double t_s = 0.0;
  int phase = 0;
  double pos2 = 0.0;      ///< squared position error [m^2]
  double rot2 = 0.0;      ///< squared rotation error [rad^2]
  bool touching = false;  ///< touching ReportSetup::contact_object
};

class SimReport {
 public:
  /// Creates `dir` if needed and opens timeseries.csv. Throws wbc::ConfigError.
  SimReport(const std::string& dir, const ReportSetup& setup);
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
  ReportSetup setup_;
  std::FILE* csv_ = nullptr;
  ErrorSums all_, contact_;
  std::vector<ErrorSums> phases_;
  std::vector<double> phase_begin_, phase_end_;
  double com_max_err_ = 0.0, pitch_max_ = 0.0, tilt_max_ = 0.0, door_max_ = 0.0;
  std::int64_t window_ticks_ = 0, wall_ok_ticks_ = 0, ee_contact_ticks_ = 0;
  double wall_force_min_seen_ = 0.0, wall_force_max_seen_ = 0.0, wall_force_sum_ = 0.0;
  std::int64_t qp_failures_ = 0, controller_failures_ = 0, contact_lost_ticks_ = 0;
  std::int64_t torque_clamped_ticks_ = 0, torque_at_limit_ticks_ = 0;
  std::int64_t wheel_slip_ticks_ = 0;
  int qp_iterations_max_ = 0;
  bool fell_ = false;
  std::vector<double> tick_us_, controller_us_;
  double tick_sum_s_ = 0.0;
  std::vector<EeTick> ee_ticks_;
  static constexpr int kPushWindowTicks = 10;  // 10 ms at the 1 kHz control period
  double hand_force_err2_ = 0.0, hand_push_max_ = 0.0, hand_push_sustained_max_ = 0.0;
  std::array<double, kPushWindowTicks> hand_push_window_{};
  std::int64_t hand_force_ticks_ = 0, hand_row_ticks_ = 0;
};

}  // namespace wbcd::sim
