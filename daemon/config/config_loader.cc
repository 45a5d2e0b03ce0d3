// Loader of config/wbcd.yaml. Each section has its own function; each value its range.
// The ranges are sanity bounds that catch unit mistakes (ms for s, degrees for radians), not
// tuning advice.

#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "common/yaml_overrides.h"
#include "common/yaml_reader.h"
#include "daemon/config/config.h"
#include "wbc/errors.h"

namespace wbcd {
namespace {

using wbc::ConfigError;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kSupportedVersion = 1;

int TaskDimension(const std::string& type, int num_joints) {
  if (type == "com" || type == "end_effector") return 6;
  if (type == "wheels" || type == "suspension") return 4;
  if (type == "base_orientation") return 3;
  return num_joints;  // posture
}

RobotConfig ReadRobot(YamlReader r) {
  RobotConfig robot;
  const std::string urdf = r.RequiredString("urdf");
  const std::filesystem::path base = std::filesystem::path(r.file()).parent_path();
  robot.urdf_path = std::filesystem::path(urdf).is_absolute() ? urdf : (base / urdf).string();
  robot.joints = r.RequiredStringList("joints", &robot.joint_lines);
  robot.joints_line = r.LineOf("joints");
  robot.nominal_posture_line = r.LineOf("nominal_posture");
  if (robot.joints.empty()) r.Fail("joints", "the joint list is empty");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    if (!seen.insert(robot.joints[i]).second) {
      throw ConfigError(r.file() + ":" + std::to_string(robot.joint_lines[i]) +
                        ": robot.joints: joint '" + robot.joints[i] + "' is listed twice");
    }
  }
  robot.arm_root_joint = r.RequiredString("arm_root_joint");
  robot.end_effector_frame = r.RequiredString("end_effector_frame");
  robot.wheel_radius_m = r.RequiredDouble("wheel_radius_m", 0.01, 1.0);
  robot.nominal_posture = r.RequiredVector("nominal_posture", static_cast<int>(robot.joints.size()),
                                           -2.0 * M_PI, 2.0 * M_PI);
  r.Finish();
  return robot;
}

TaskConfig ReadTask(YamlReader r, int num_joints) {
  TaskConfig task;
  task.name = r.RequiredString("name");
  task.type = r.RequiredChoice(
      "type", {"com", "wheels", "end_effector", "base_orientation", "suspension", "posture"});
  task.priority = r.RequiredInt("priority", 0, 100);
  const int dim = TaskDimension(task.type, num_joints);
  task.weight = r.RequiredVector("weight", dim, 1e-9, 1e9);
  task.kp = r.RequiredVector("kp", dim, 0.0, 1e5);
  task.kd = r.RequiredVector("kd", dim, 0.0, 1e4);
  if (task.type == "com") {
    task.com_angular = r.OptionalChoice("angular", "base_orientation",
                                        {"base_orientation", "momentum"}) == "momentum"
                           ? wbc::ComAngular::kMomentum
                           : wbc::ComAngular::kBaseOrientation;
    if (task.com_angular == wbc::ComAngular::kMomentum && !task.kp.head<3>().isZero()) {
      r.Fail("kp",
             "angular: momentum has no orientation to pull; the first three entries must "
             "be 0");
    }
  } else if (r.Has("angular")) {
    r.Fail("angular", "only a task of type com has angular rows to choose");
  }
  r.Finish();
  return task;
}

// controller.hand_force (docs/configuration.md; wbc/controller/hand_force.h).
wbc::HandForceParams ReadHandForce(YamlReader r) {
  wbc::HandForceParams p;
  p.force_gain = r.OptionalDouble("force_gain", p.force_gain, 0.0, 10.0);
  p.force_integral_gain =
      r.OptionalDouble("force_integral_gain", p.force_integral_gain, 0.0, 1000.0);
  p.normal_damping = r.OptionalDouble("normal_damping", p.normal_damping, 0.0, 1000.0);
  p.filter_time_s = r.OptionalDouble("filter_time_s", p.filter_time_s, 0.0, 1.0);
  p.max_force_n = r.OptionalDouble("max_force_n", p.max_force_n, 0.0, 1000.0);
  p.max_normal_accel_m_s2 =
      r.OptionalDouble("max_normal_accel_m_s2", p.max_normal_accel_m_s2, 0.0, 100.0);
  p.contact_offset_m = r.OptionalDouble("contact_offset_m", p.contact_offset_m, 0.0, 0.5);
  r.Finish();
  return p;
}

// controller.hand_load (docs/configuration.md; wbc/controller/hand_load.h).
wbc::HandLoadParams ReadHandLoad(YamlReader r) {
  wbc::HandLoadParams p;
  p.force_gain = r.RequiredDouble("force_gain", 0.0, 1e4);
  p.moment_gain = r.RequiredDouble("moment_gain", 0.0, 1e3);
  p.max_force_n = r.RequiredDouble("max_force_n", 0.0, 500.0);
  p.max_moment_nm = r.RequiredDouble("max_moment_nm", 0.0, 100.0);
  p.learn_max_error_m = r.RequiredDouble("learn_max_error_m", 0.0, 1.0);
  p.learn_max_rotation_rad = r.RequiredDouble("learn_max_rotation_rad", 0.0, 3.2);
  p.learn_min_limit_distance_rad = r.RequiredDouble("learn_min_limit_distance_rad", 0.0, 1.0);
  r.Finish();
  return p;
}

// controller.slip (docs/configuration.md; wbc/controller/wheel_slip.h).
wbc::SlipDetectionParams ReadSlipDetection(YamlReader r) {
  wbc::SlipDetectionParams p;
  p.on_speed_m_s = r.OptionalDouble("on_speed_m_s", p.on_speed_m_s, 1e-3, 10.0);
  p.off_speed_m_s = r.OptionalDouble("off_speed_m_s", p.off_speed_m_s, 0.0, 10.0);
  if (p.off_speed_m_s > p.on_speed_m_s) r.Fail("off_speed_m_s", "is above on_speed_m_s");
  p.confirm_ticks = r.OptionalInt("confirm_ticks", p.confirm_ticks, 1, 10000);
  p.release_ticks = r.OptionalInt("release_ticks", p.release_ticks, 1, 100000);
  // 0 would leave a slipping wheel no tangential force at all; 1 is detection only.
  p.friction_scale = r.OptionalDouble("friction_scale", p.friction_scale, 0.05, 1.0);
  r.Finish();
  return p;
}

ControllerConfig ReadController(YamlReader r, int num_joints) {
  ControllerConfig c;
  const std::string formulation =
      r.OptionalChoice("formulation", "nullspace_opspace",
                       {"nullspace_opspace", "nullspace_jointspace", "weighted", "hierarchical"});
  c.formulation = formulation == "nullspace_opspace"      ? Formulation::kNullspaceOpspace
                  : formulation == "nullspace_jointspace" ? Formulation::kNullspaceJointspace
                  : formulation == "weighted"             ? Formulation::kWeighted
                                                          : Formulation::kHierarchical;
  c.contact_consistent_nullspace =
      r.OptionalChoice("nullspace_metric", "contact_consistent",
                       {"contact_consistent", "inverse_inertia"}) == "contact_consistent";
  c.truncation =
      r.OptionalChoice("eigen_truncation", "trace", {"trace", "task_inertia"}) == "task_inertia"
          ? wbc::TruncationRule::kTaskInertia
          : wbc::TruncationRule::kTrace;
  c.eigen_threshold = r.OptionalDouble("eigen_threshold", 1e-6, 1e-12, 1e-1);
  c.task_inertia_threshold = r.OptionalDouble("task_inertia_threshold", 0.05, 0.0, 0.9);
  c.regularization = r.OptionalDouble("regularization", 1e-6, 0.0, 1.0);
  c.friction_mu = r.RequiredDouble("friction_mu", 0.0, 1.5);
  c.normal_force_min_n = r.OptionalDouble("normal_force_min_n", 10.0, 0.0, 1e4);
  c.normal_force_max_n = r.OptionalDouble("normal_force_max_n", 1500.0, 0.0, 1e5);
  if (c.normal_force_min_n > c.normal_force_max_n) {
    r.Fail("normal_force_min_n", "is above normal_force_max_n");
  }
  // The margins (docs/controller.md, "Margins").
  c.friction_margin = r.OptionalDouble("friction_margin", 0.0, 0.0, 0.9);
  if (r.Has("slip")) c.slip = ReadSlipDetection(r.RequiredMap("slip"));
  c.measurement_latency_s = r.OptionalDouble("measurement_latency_s", 0.0, 0.0, 0.1);
  // Removed, and named rather than left to the unknown-key error: a file that relied on it
  // gets the reason and where its gains went.
  if (r.Has("wheel_impedance")) {
    r.Fail("wheel_impedance",
           "is no longer a key: eq. (27)'s wheel impedance is the wheels task's kp and kd, "
           "inside the QP (docs/controller.md, \"Eq. (27): the wheel impedance\")");
  }
  c.qp_max_iterations = r.OptionalInt("qp_max_iterations", 200, 1, 100000);
  c.qp_time_budget_s = r.OptionalDouble("qp_time_budget_s", 4e-4, 1e-6, 1.0);
  std::map<int, std::string> by_priority;
  for (YamlReader& task_reader : r.RequiredMapList("tasks")) {
    const int line = task_reader.LineOf("");
    TaskConfig task = ReadTask(task_reader, num_joints);
    const auto [it, inserted] = by_priority.emplace(task.priority, task.name);
    if (!inserted) {
      throw ConfigError(r.file() + ":" + std::to_string(line) + ": controller.tasks: task '" +
                        task.name + "' has the same priority " + std::to_string(task.priority) +
                        " as task '" + it->second + "'");
    }
    for (const TaskConfig& other : c.tasks) {
      if (other.name == task.name) {
        throw ConfigError(r.file() + ":" + std::to_string(line) +
                          ": controller.tasks: task name '" + task.name + "' is used twice");
      }
    }
    c.tasks.push_back(std::move(task));
  }
  if (c.tasks.empty()) r.Fail("tasks", "the task stack is empty");
  if (r.Has("hand_force")) c.hand_force = ReadHandForce(r.RequiredMap("hand_force"));
  if (r.Has("hand_load")) c.hand_load = ReadHandLoad(r.RequiredMap("hand_load"));
  std::sort(c.tasks.begin(), c.tasks.end(),
            [](const TaskConfig& a, const TaskConfig& b) { return a.priority < b.priority; });
  r.Finish();
  return c;
}

ReferenceLimits ReadReferenceLimits(YamlReader r) {
  ReferenceLimits l;
  l.com_z_min_m = r.OptionalDouble("com_z_min_m", l.com_z_min_m, 0.0, 10.0);
  l.com_z_max_m = r.OptionalDouble("com_z_max_m", l.com_z_max_m, 0.0, 10.0);
  if (l.com_z_min_m >= l.com_z_max_m) r.Fail("com_z_min_m", "is not below com_z_max_m");
  l.max_abs_xy_m = r.OptionalDouble("max_abs_xy_m", l.max_abs_xy_m, 1.0, 1e6);
  l.max_speed_m_s = r.OptionalDouble("max_speed_m_s", l.max_speed_m_s, 0.0, 100.0);
  l.max_accel_m_s2 = r.OptionalDouble("max_accel_m_s2", l.max_accel_m_s2, 0.0, 1e4);
  l.max_angular_rate_rad_s =
      r.OptionalDouble("max_angular_rate_rad_s", l.max_angular_rate_rad_s, 0.0, 100.0);
  l.max_angular_accel_rad_s2 =
      r.OptionalDouble("max_angular_accel_rad_s2", l.max_angular_accel_rad_s2, 0.0, 1e5);
  l.max_wheel_rate_rad_s =
      r.OptionalDouble("max_wheel_rate_rad_s", l.max_wheel_rate_rad_s, 0.0, 1000.0);
  l.max_wheel_accel_rad_s2 =
      r.OptionalDouble("max_wheel_accel_rad_s2", l.max_wheel_accel_rad_s2, 0.0, 1e5);
  l.max_ee_distance_m = r.OptionalDouble("max_ee_distance_m", l.max_ee_distance_m, 0.1, 100.0);
  l.max_suspension_x_m = r.OptionalDouble("max_suspension_x_m", l.max_suspension_x_m, 0.0, 10.0);
  l.max_validity_s = r.OptionalDouble("max_validity_s", l.max_validity_s, 1e-3, 3600.0);
  l.max_com_rate_m_s = r.OptionalDouble("max_com_rate_m_s", l.max_com_rate_m_s, 0.0, 100.0);
  l.max_ee_rate_m_s = r.OptionalDouble("max_ee_rate_m_s", l.max_ee_rate_m_s, 0.0, 100.0);
  l.jump_tolerance_m = r.OptionalDouble("jump_tolerance_m", l.jump_tolerance_m, 0.0, 10.0);
  l.resume_tolerance_m = r.OptionalDouble("resume_tolerance_m", l.resume_tolerance_m, 0.0, 10.0);
  r.Finish();
  return l;
}

GovernorLimits ReadGovernorLimits(YamlReader r) {
  GovernorLimits g;
  auto read = [&r](const char* key, double* value, double min, double max) {
    *value = r.OptionalDouble(key, *value, min, max);
  };
  read("com_max_error_xy_m", &g.com_max_error_xy_m, 0.0, 1.0);
  read("com_max_error_z_m", &g.com_max_error_z_m, 0.0, 1.0);
  read("com_height_min_m", &g.com_height_min_m, 0.0, 2.0);
  read("com_height_max_m", &g.com_height_max_m, 0.0, 2.0);
  read("max_speed_m_s", &g.max_speed_m_s, 0.0, 10.0);
  read("max_accel_m_s2", &g.max_accel_m_s2, 0.0, 50.0);
  read("max_lateral_speed_m_s", &g.max_lateral_speed_m_s, 0.0, 10.0);
  read("max_vertical_speed_m_s", &g.max_vertical_speed_m_s, 0.0, 10.0);
  read("max_tilt_rate_rad_s", &g.max_tilt_rate_rad_s, 0.0, 20.0);
  read("com_max_support_offset_x_m", &g.com_max_support_offset_x_m, 0.0, 1.0);
  read("com_max_support_offset_y_m", &g.com_max_support_offset_y_m, 0.0, 1.0);
  read("max_yaw_rate_rad_s", &g.max_yaw_rate_rad_s, 0.0, 20.0);
  read("max_wheel_disagreement_m_s", &g.max_wheel_disagreement_m_s, 0.0, 10.0);
  read("max_wheel_drift_m_s", &g.max_wheel_drift_m_s, 0.0, 10.0);
  read("max_tilt_rad", &g.max_tilt_rad, 0.0, 1.5);
  read("max_yaw_error_rad", &g.max_yaw_error_rad, 0.0, 3.2);
  read("max_angular_rate_rad_s", &g.max_angular_rate_rad_s, 0.0, 20.0);
  read("max_wheel_angle_error_rad", &g.max_wheel_angle_error_rad, 0.0, 10.0);
  read("ee_max_error_m", &g.ee_max_error_m, 0.0, 2.0);
  read("ee_max_reach_m", &g.ee_max_reach_m, 0.0, 3.0);
  read("ee_max_rotation_error_rad", &g.ee_max_rotation_error_rad, 0.0, 3.2);
  read("ee_max_rotation_rate_rad_s", &g.ee_max_rotation_rate_rad_s, 0.0, 100.0);
  read("ee_max_speed_m_s", &g.ee_max_speed_m_s, 0.0, 10.0);
  read("ee_max_accel_m_s2", &g.ee_max_accel_m_s2, 0.0, 100.0);
  read("ee_max_angular_rate_rad_s", &g.ee_max_angular_rate_rad_s, 0.0, 50.0);
  read("ee_max_angular_accel_rad_s2", &g.ee_max_angular_accel_rad_s2, 0.0, 1000.0);
  read("com_max_demand_m_s2", &g.com_max_demand_m_s2, 0.0, 100.0);
  read("com_max_angular_demand_rad_s2", &g.com_max_angular_demand_rad_s2, 0.0, 1000.0);
  read("wheel_max_demand_rad_s2", &g.wheel_max_demand_rad_s2, 0.0, 10000.0);
  read("ee_max_demand_m_s2", &g.ee_max_demand_m_s2, 0.0, 1000.0);
  read("ee_max_angular_demand_rad_s2", &g.ee_max_angular_demand_rad_s2, 0.0, 10000.0);
  read("com_max_velocity_error_m_s", &g.com_max_velocity_error_m_s, 0.0, 10.0);
  read("com_max_angular_rate_error_rad_s", &g.com_max_angular_rate_error_rad_s, 0.0, 20.0);
  read("wheel_max_rate_error_rad_s", &g.wheel_max_rate_error_rad_s, 0.0, 100.0);
  read("posture_limit_margin_rad", &g.posture_limit_margin_rad, 0.0, 1.0);
  read("max_suspension_offset_m", &g.max_suspension_offset_m, 0.0, 1.0);
  read("max_suspension_rate_m_s", &g.max_suspension_rate_m_s, 0.0, 10.0);
  read("hand_force_max_rate_n_s", &g.hand_force_max_rate_n_s, 0.0, 1e4);
  read("hand_force_axis_max_rate_rad_s", &g.hand_force_axis_max_rate_rad_s, 0.0, 100.0);
  if (g.com_height_min_m > g.com_height_max_m) {
    r.Fail("com_height_min_m", "must not exceed com_height_max_m");
  }
  r.Finish();
  return g;
}

EstimatorLimits ReadEstimatorLimits(YamlReader r) {
  EstimatorLimits e;
  e.max_speed = r.OptionalDouble("max_speed", e.max_speed, 1.0, 1e4);
  e.joint_limit_margin = r.OptionalDouble("joint_limit_margin", e.joint_limit_margin, 0.0, 1.0);
  // Below 1 a joint at its own URDF velocity limit would be a fault.
  e.velocity_limit_factor =
      r.OptionalDouble("velocity_limit_factor", e.velocity_limit_factor, 1.0, 10.0);
  r.Finish();
  return e;
}

SafetyConfig ReadSafety(YamlReader r) {
  SafetyConfig s;
  s.qp_failure_ticks = r.OptionalInt("qp_failure_ticks", 10, 1, 10000);
  s.reference_timeout_s = r.OptionalDouble("reference_timeout_s", 0.1, 1e-3, 10.0);
  s.overrun_streak = r.OptionalInt("overrun_streak", 5, 1, 10000);
  // Bounded by the unit's stop timeout (kMaxDampingDurationS, config.h says why).
  s.damping_duration_s = r.OptionalDouble("damping_duration_s", 1.0, 0.0, kMaxDampingDurationS);
  s.joint_damping_nms = r.OptionalDouble("joint_damping_nms", 20.0, 0.0, 1e4);
  s.sensor_timeout_s = r.OptionalDouble("sensor_timeout_s", 0.005, 1e-4, 10.0);
  s.command_dwell_s = r.OptionalDouble("command_dwell_s", s.command_dwell_s, 0.0, 10.0);
  s.command_max_age_s = r.OptionalDouble("command_max_age_s", s.command_max_age_s, 0.01, 60.0);
  if (r.Has("governor")) s.governor = ReadGovernorLimits(r.RequiredMap("governor"));
  if (r.Has("estimator")) s.estimator = ReadEstimatorLimits(r.RequiredMap("estimator"));
  // Optional as a whole: without the section every limit has its default.
  if (r.Has("reference_limits"))
    s.reference_limits = ReadReferenceLimits(r.RequiredMap("reference_limits"));
  r.Finish();
  return s;
}

LcmConfig ReadLcm(YamlReader r) {
  LcmConfig l;
  l.url = r.OptionalString("url", "udpm://239.255.76.67:7667?ttl=0");
  auto is_lcm_url = [](const std::string& u) {
    return u.rfind("udpm://", 0) == 0 || u.rfind("memq://", 0) == 0 || u.rfind("file://", 0) == 0;
  };
  if (!is_lcm_url(l.url)) {
    r.Fail("url", "'" + l.url + "' is not an LCM URL (udpm://, memq:// or file://)");
  }
  l.state_url = r.OptionalString("state_url", l.url);
  if (!is_lcm_url(l.state_url)) {
    r.Fail("state_url", "'" + l.state_url + "' is not an LCM URL (udpm://, memq:// or file://)");
  }
  // memq:// and file:// exist only inside one LCM instance: two URLs would never meet.
  if (l.state_url != l.url &&
      (l.url.rfind("udpm://", 0) != 0 || l.state_url.rfind("udpm://", 0) != 0)) {
    r.Fail("state_url", "'" + l.state_url + "' differs from url '" + l.url +
                            "': only two udpm:// URLs can differ (memq and file are in-process)");
  }
  YamlReader ch = r.RequiredMap("channels");
  l.state_channel = ch.OptionalString("state", "WBCD_STATE");
  l.reference_channel = ch.OptionalString("reference", "WBCD_REFERENCE");
  l.command_channel = ch.OptionalString("command", "WBCD_COMMAND");
  l.status_channel = ch.OptionalString("status", "WBCD_STATUS");
  l.hal_status_channel = ch.OptionalString("hal_status", "WBCD_HAL_STATUS");
  ch.Finish();
  l.status_rate_hz = r.OptionalDouble("status_rate_hz", 100.0, 0.1, 1000.0);
  r.Finish();
  return l;
}

RealtimeConfig ReadRealtime(YamlReader r) {
  RealtimeConfig rt;
  rt.enabled = r.OptionalBool("enabled", true);
  rt.priority = r.OptionalInt("priority", 80, 1, 99);
  rt.cpu = r.OptionalInt("cpu", 1, -1, 1023);
  r.Finish();
  return rt;
}

}  // namespace

Config LoadConfig(const std::string& path, std::vector<std::string>* defaults,
                  const std::vector<std::string>& overrides) {
  auto log = std::make_shared<DefaultsLog>();
  YamlReader root = overrides.empty()
                        ? YamlReader::FromFile(path, log)
                        : YamlReader(LoadWithOverrides(path, overrides), path, "", log);
  Config config;
  config.source = path;
  config.version = root.RequiredInt("version", 1, 1000);
  if (config.version != kSupportedVersion) {
    root.Fail("version", "version " + std::to_string(config.version) +
                             " is not supported (this build reads version " +
                             std::to_string(kSupportedVersion) + ")");
  }
  config.control_period_s = root.RequiredDouble("control_period_s", 1e-4, 0.1);
  const std::string backend = root.RequiredChoice("backend", {"sim", "can"});
  config.backend = backend == "sim" ? BackendType::kSim : BackendType::kCan;
  const std::string can_map = root.OptionalString("can_map", "");
  if (!can_map.empty()) {
    const std::filesystem::path base = std::filesystem::path(path).parent_path();
    config.can_map_path =
        std::filesystem::path(can_map).is_absolute() ? can_map : (base / can_map).string();
  } else if (config.backend == BackendType::kCan) {
    root.Fail("backend", "backend: can needs can_map: (the CAN map file, docs/can.md)");
  }
  config.robot = ReadRobot(root.RequiredMap("robot"));
  config.controller =
      ReadController(root.RequiredMap("controller"), static_cast<int>(config.robot.joints.size()));
  config.safety = ReadSafety(root.RequiredMap("safety"));
  // The validator refuses a hand force above the controller's own bound (docs/daemon.md,
  // "Reference validation"): one value, controller.hand_force.max_force_n.
  config.safety.reference_limits.max_hand_force_n = config.controller.hand_force.max_force_n;
  config.lcm = ReadLcm(root.RequiredMap("lcm"));
  config.realtime = ReadRealtime(root.RequiredMap("realtime"));
  root.Finish();
  if (defaults != nullptr) defaults->insert(defaults->end(), log->begin(), log->end());
  return config;
}

namespace {

// robot.arm_root_joint names no movable joint of `urdf`: the error is the YAML file's, at the
// key's line. Config keeps no line for this key, so the file is read again (an override replaces
// the value of a key the file has, so the line is the file's in every case).
[[noreturn]] void FailArmRootJoint(const Config& config, const std::string& urdf) {
  const int line =
      YamlReader::FromFile(config.source, nullptr).RequiredMap("robot").LineOf("arm_root_joint");
  throw ConfigError(config.source + ":" + std::to_string(line) + ": robot.arm_root_joint: '" +
                    config.robot.arm_root_joint + "' is not a movable joint of " + urdf);
}

}  // namespace

void CheckAgainstModel(const Config& config, const wbc::Model& model) {
  const RobotConfig& robot = config.robot;
  const std::vector<std::string> urdf_joints = model.JointNames();
  const std::set<std::string> in_urdf(urdf_joints.begin(), urdf_joints.end());
  const std::set<std::string> in_yaml(robot.joints.begin(), robot.joints.end());
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    if (in_urdf.count(robot.joints[i]) == 0) {
      throw ConfigError(config.source + ":" + std::to_string(robot.joint_lines[i]) +
                        ": robot.joints: joint '" + robot.joints[i] +
                        "' is not a movable joint of " + model.source());
    }
  }
  for (const std::string& joint : urdf_joints) {
    if (in_yaml.count(joint) == 0) {
      throw ConfigError(config.source + ":" + std::to_string(robot.joints_line) +
                        ": robot.joints: the URDF " + model.source() + " has joint '" + joint +
                        "', which the configuration does not list");
    }
  }
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    if (robot.joints[i] != urdf_joints[i]) {
      throw ConfigError(config.source + ":" + std::to_string(robot.joint_lines[i]) +
                        ": robot.joints: entry " + std::to_string(i) + " is '" + robot.joints[i] +
                        "' but the URDF declares '" + urdf_joints[i] +
                        "' there (the joint order is the URDF's declaration order)");
    }
  }
  if (model.FindJoint(robot.arm_root_joint) < 0) FailArmRootJoint(config, model.source());
  if (model.FindFrame(robot.end_effector_frame) < 0 &&
      model.FindBody(robot.end_effector_frame) < 0) {
    throw ConfigError(config.source + ": robot.end_effector_frame: '" + robot.end_effector_frame +
                      "' is not a link of " + model.source());
  }
  const Eigen::VectorXd lower = model.JointLowerLimits();
  const Eigen::VectorXd upper = model.JointUpperLimits();
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    const double q = robot.nominal_posture(i);
    if (q < lower(i) || q > upper(i)) {
      throw ConfigError(config.source + ":" + std::to_string(robot.nominal_posture_line) +
                        ": robot.nominal_posture[" + std::to_string(i) +
                        "] = " + std::to_string(q) + " rad is outside the limits of joint '" +
                        urdf_joints[static_cast<std::size_t>(i)] + "' [" +
                        std::to_string(lower(i)) + ", " + std::to_string(upper(i)) + "]");
    }
  }
}

LoadedRobot LoadConfigAndModel(const std::string& config_path, std::vector<std::string>* defaults,
                               const std::vector<std::string>& overrides) {
  Config config = LoadConfig(config_path, defaults, overrides);
  const std::string& urdf = config.robot.urdf_path;
  std::optional<wbc::Model> model;
  try {
    model.emplace(wbc::Model::FromUrdfFile(urdf, config.robot.arm_root_joint));
  } catch (const ConfigError&) {
    // The model loader groups the bodies under the arm root, so a bad robot.arm_root_joint
    // fails there, naming the URDF. Only on this error path: the URDF is loaded again without
    // the arm group; if that loads and lacks the joint, the error is the YAML file's, else the
    // URDF's own error stands.
    if (wbc::Model::FromUrdfFile(urdf, "").FindJoint(config.robot.arm_root_joint) < 0) {
      FailArmRootJoint(config, urdf);
    }
    throw;
  }
  CheckAgainstModel(config, *model);
  return LoadedRobot{std::move(config), std::move(*model)};
}

const char* ToString(BackendType backend) { return backend == BackendType::kSim ? "sim" : "can"; }

}  // namespace wbcd
