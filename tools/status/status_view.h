#pragma once
// wbcd-status's view (docs/tools.md, "The status view"): what the daemon publishes on its state
// port (wbc_status_t, robot_state_t, hal_status_t), turned into a terminal page or one JSON
// object. Kept apart from the LCM loop so that a test can feed it messages.

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <wbcd/hal_status_t.hpp>
#include <wbcd/robot_state_t.hpp>
#include <wbcd/wbc_status_t.hpp>

namespace wbcd::status {

/// What the configuration says about the robot: the joints as the model has them (names from
/// config robot.joints, limits [rad, rad/s, Nm]) and, with a CAN map, each node's bus.
struct RobotInfo {
  std::vector<std::string> names;
  std::vector<double> lower, upper, velocity, effort;
  std::map<std::string, std::string> device_bus;  ///< node name -> bus name (the CAN map)
};

/// The latest message of each kind, when it came (CLOCK_MONOTONIC [us], -1: never), and the
/// recent tick times for the percentiles.
class StatusInputs {
 public:
  void OnStatus(const wbc_status_t& m, std::int64_t now_us);
  void OnState(const robot_state_t& m, std::int64_t now_us);
  void OnHal(const hal_status_t& m, std::int64_t now_us);

  /// Tick time percentile over the statuses of the last kWindowUs [us]; NaN without samples.
  double TickTimePercentile(double p) const;

  static constexpr std::int64_t kWindowUs = 10'000'000;  ///< percentile window [us]

  wbc_status_t status{};
  robot_state_t state{};
  hal_status_t hal{};
  std::int64_t status_us = -1, state_us = -1, hal_us = -1;
  std::int64_t statuses = 0, states = 0, hals = 0;
  std::int64_t malformed = 0;

 private:
  std::deque<std::pair<std::int64_t, double>> tick_times_;  // (receipt [us], tick_time_us)
};

/// The name of a wbc_status_t.MODE_* value ("ACTIVE"), "?" for another.
std::string ModeName(int mode);

/// The faults now: the last transition when its reason is a fault (sensor, drive, bus, backend,
/// state, QP, reference, limit, overrun), every device that is offline or in fault with its
/// bus (from `robot`), and every bus that is not error-active. One line each.
std::vector<std::string> Faults(const StatusInputs& in, const RobotInfo& robot);

/// The terminal page at `now_us` (CLOCK_MONOTONIC [us]), lines of at most `width` characters.
std::string FormatText(const StatusInputs& in, const RobotInfo& joints, const std::string& url,
                       std::int64_t now_us, int width);

/// The same facts as one JSON object (wbcd-status --once).
nlohmann::json ToJson(const StatusInputs& in, const RobotInfo& joints, std::int64_t now_us);

}  // namespace wbcd::status
