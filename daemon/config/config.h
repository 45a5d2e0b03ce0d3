#pragma once
// The typed start-up configuration of wbcd (config/wbcd.yaml; schema in docs/configuration.md).
// Loaded once at start-up; every field is plain data with its unit in the comment.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "daemon/config/estimator_limits.h"
#include "daemon/config/governor_limits.h"
#include "daemon/config/reference_limits.h"
#include "wbc/controller/controller_params.h"
#include "wbc/model.h"

namespace wbcd {

enum class BackendType { kSim, kCan };

struct RobotConfig {
  std::string urdf_path;            ///< resolved against the YAML file's folder
  std::vector<std::string> joints;  ///< actuated joints in velocity order (must match the URDF)
  std::vector<int> joint_lines;     ///< line of each entry of `joints`, for messages
  int joints_line = 0;              ///< line of the `joints` key
  int nominal_posture_line = 0;     ///< line of the `nominal_posture` key
  std::string arm_root_joint;       ///< first joint of the arm (its subtree is the arm set)
  std::string end_effector_frame;   ///< URDF link of the end effector
  double wheel_radius_m = 0.0;      ///< rolling radius of every wheel [m]
  /// Nominal standing posture, joint positions in velocity order [rad].
  Eigen::VectorXd nominal_posture;
};

using wbc::ControllerConfig;
using wbc::Formulation;
using wbc::TaskConfig;

/// Longest damping phase the loader accepts [s]. systemd/wbcd.service's TimeoutStopSec (10 s)
/// must cover a shutdown's damping phase and the final status, or systemd kills the daemon
/// mid-damping; test/daemon/systemd_stop_timeout_test.cc checks the unit against this.
inline constexpr double kMaxDampingDurationS = 5.0;

struct SafetyConfig {
  int qp_failure_ticks = 10;         ///< consecutive QP failures before FAULT
  double reference_timeout_s = 0.1;  ///< no valid reference for longer: hold and brake
  int overrun_streak = 5;            ///< consecutive tick overruns before DAMPING
  double damping_duration_s = 1.0;   ///< DAMPING phase before torque off [s]
  double joint_damping_nms = 20.0;   ///< DAMPING torque gain [N m s/rad]
  double sensor_timeout_s = 0.005;   ///< a device silent for longer is a fault [s]
  /// ENABLE, CLEAR_FAULT and RELEASE_ESTOP are refused this long after a mode change [s]
  double command_dwell_s = 0.5;
  /// A command (E-stop aside) whose utime is further than this from its receive time is stale [s]
  double command_max_age_s = 1.0;
  ReferenceLimits reference_limits;
  GovernorLimits governor;
  EstimatorLimits estimator;
};

// Two URLs (docs/daemon.md, "LCM URLs"): what the daemon reads (commands, references) and what it
// publishes (state, status), on different ports, so that a flood of the inputs' port never
// reaches a receiver of the state (the logger, the planner) and the reverse.
struct LcmConfig {
  std::string url;        ///< inputs: commands and references (the daemon's receive socket)
  std::string state_url;  ///< outputs: state, status, hal status (default: `url`)
  std::string state_channel;
  std::string reference_channel;
  std::string command_channel;
  std::string status_channel;
  std::string hal_status_channel;
  double status_rate_hz = 100.0;
};

struct RealtimeConfig {
  bool enabled = true;  ///< false: run without SCHED_FIFO/mlockall (tests, laptops)
  int priority = 80;    ///< SCHED_FIFO priority 1..99
  int cpu = 1;          ///< CPU the RT thread is pinned to, -1 for none
};

struct Config {
  std::string source;  ///< the file it was loaded from
  int version = 1;
  double control_period_s = 0.001;
  BackendType backend = BackendType::kSim;
  /// The CAN map (config/can/*.yaml, docs/can.md), absolute or relative to the cwd; empty when
  /// the file names none. Required with backend: can.
  std::string can_map_path;
  RobotConfig robot;
  ControllerConfig controller;
  SafetyConfig safety;
  LcmConfig lcm;
  RealtimeConfig realtime;
};

/// Loads and validates `path`. Throws wbc::ConfigError naming file, line and key for unknown
/// keys, missing required keys, wrong types and out-of-range values. Defaults that were applied
/// are appended to `defaults` if it is not null. `overrides` ("a.b=value", yaml_overrides.h)
/// are applied to the file before it is read.
Config LoadConfig(const std::string& path, std::vector<std::string>* defaults = nullptr,
                  const std::vector<std::string>& overrides = {});

/// Checks that the configured joint list is the model's, in the same order; throws naming the
/// joint and the file and line of the entry (a joint in the YAML but not the URDF, the reverse,
/// or the two in a different order). Also checks the end-effector frame and the nominal posture
/// against the joint limits.
void CheckAgainstModel(const Config& config, const wbc::Model& model);

/// Loads the configuration and the model it names, and cross-checks them.
struct LoadedRobot {
  Config config;
  wbc::Model model;
};
LoadedRobot LoadConfigAndModel(const std::string& config_path,
                               std::vector<std::string>* defaults = nullptr,
                               const std::vector<std::string>& overrides = {});

const char* ToString(BackendType backend);

}  // namespace wbcd
