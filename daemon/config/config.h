#pragma once
// The typed start-up configuration of wbcd (config/wbcd.yaml; schema in docs/configuration.md).
// Loaded once at start-up; every field is plain data with its unit in the comment.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "wbc/model.h"

namespace wbcd {

enum class BackendType { kSim, kCan };
enum class Formulation { kNullspaceOpspace, kNullspaceJointspace, kWeighted };

struct RobotConfig {
  std::string urdf_path;            ///< resolved against the YAML file's folder
  std::vector<std::string> joints;  ///< actuated joints in velocity order (must match the URDF)
  std::vector<int> joint_lines;     ///< line of each entry of `joints`, for messages
  std::string arm_root_joint;       ///< first joint of the arm (its subtree is the arm set)
  std::string end_effector_frame;   ///< URDF link of the end effector
  double wheel_radius_m = 0.0;      ///< rolling radius of every wheel [m]
  /// Nominal standing posture, joint positions in velocity order [rad].
  Eigen::VectorXd nominal_posture;
};

/// One task of the stack. Its dimension follows from its type:
/// com 6, wheels 4, end_effector 6, base_orientation 3, suspension 4, posture = joints.
struct TaskConfig {
  std::string name;
  std::string type;
  int priority = 0;        ///< 0 = highest; equal priorities are not allowed
  Eigen::VectorXd weight;  ///< diagonal of W (dimensionless, > 0)
  Eigen::VectorXd kp;      ///< stiffness [1/s^2] (task-space acceleration per unit error)
  Eigen::VectorXd kd;      ///< damping [1/s]
};

struct ControllerConfig {
  Formulation formulation = Formulation::kNullspaceOpspace;
  double eigen_threshold = 1e-6;     ///< eq. (20): eigenvalues below it are truncated
  double regularization = 1e-6;      ///< eps of H = A W A' + eps I
  double friction_mu = 0.6;          ///< friction pyramid coefficient (-)
  double normal_force_min_n = 10.0;  ///< per wheel [N]
  double normal_force_max_n = 1500.0;
  int qp_max_iterations = 200;
  double qp_time_budget_s = 4e-4;  ///< wall-time budget of one QP solve [s]
  std::vector<TaskConfig> tasks;   ///< in priority order after loading
};

struct SafetyConfig {
  int qp_failure_ticks = 10;         ///< consecutive QP failures before FAULT
  double reference_timeout_s = 0.1;  ///< no valid reference for longer: hold and brake
  int overrun_streak = 5;            ///< consecutive tick overruns before DAMPING
  double damping_duration_s = 1.0;   ///< DAMPING phase before torque off [s]
  double joint_damping_nms = 20.0;   ///< DAMPING torque gain [N m s/rad]
  double sensor_timeout_s = 0.005;   ///< a device silent for longer is a fault [s]
};

struct LcmConfig {
  std::string url;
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
  RobotConfig robot;
  ControllerConfig controller;
  SafetyConfig safety;
  LcmConfig lcm;
  RealtimeConfig realtime;
};

/// Loads and validates `path`. Throws wbc::ConfigError naming file, line and key for unknown
/// keys, missing required keys, wrong types and out-of-range values. Defaults that were applied
/// are appended to `defaults` if it is not null.
Config LoadConfig(const std::string& path, std::vector<std::string>* defaults = nullptr);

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
                               std::vector<std::string>* defaults = nullptr);

const char* ToString(Formulation formulation);
const char* ToString(BackendType backend);

}  // namespace wbcd
