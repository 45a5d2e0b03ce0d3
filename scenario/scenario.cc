#include "scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>

#include "common/yaml_overrides.h"
#include "common/yaml_reader.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/errors.h"

namespace wbcd::sim {
namespace {

using wbc::ConfigError;

constexpr const char* kConfigPrefix = "config.";

// Lateral extent of a terrain piece (sim_backend/terrain.h): optional, both tracks by default.
LateralExtent ReadLateral(YamlReader& r) {
  LateralExtent l;
  l.y_center_m = r.OptionalDouble("y_center_m", 0.0, -10.0, 10.0);
  l.half_width_m = r.OptionalDouble("half_width_m", 3.0, 0.01, 10.0);
  return l;
}

std::vector<BumpParams> ReadBumps(YamlReader& world) {
  std::vector<BumpParams> bumps;
  if (!world.Has("bumps")) return bumps;
  for (YamlReader& b : world.RequiredMapList("bumps")) {
    BumpParams s;
    s.x_center_m = b.RequiredDouble("x_center_m", -1e3, 1e3);
    s.height_m = b.RequiredDouble("height_m", 0.001, 0.2);
    s.length_m = b.RequiredDouble("length_m", 0.05, 10.0);
    const LateralExtent lateral = ReadLateral(b);
    s.y_center_m = lateral.y_center_m;
    s.half_width_m = lateral.half_width_m;
    b.Finish();
    bumps.push_back(s);
  }
  return bumps;
}

std::vector<SlopeParams> ReadSlopes(YamlReader& world) {
  std::vector<SlopeParams> slopes;
  if (!world.Has("slopes")) return slopes;
  for (YamlReader& r : world.RequiredMapList("slopes")) {
    SlopeParams s;
    s.x_start_m = r.RequiredDouble("x_start_m", -1e3, 1e3);
    s.angle_rad = r.RequiredDouble("angle_rad", 0.001, 0.5);
    s.length_m = r.RequiredDouble("length_m", 0.05, 100.0);
    s.plateau_length_m = r.OptionalDouble("plateau_length_m", 100.0, 0.0, 1e3);
    s.lateral = ReadLateral(r);
    r.Finish();
    slopes.push_back(s);
  }
  return slopes;
}

std::vector<StepParams> ReadSteps(YamlReader& world) {
  std::vector<StepParams> steps;
  if (!world.Has("steps")) return steps;
  for (YamlReader& r : world.RequiredMapList("steps")) {
    StepParams s;
    s.x_m = r.RequiredDouble("x_m", -1e3, 1e3);
    // Above the wheel radius (0.1 m) a wheel meets a wall, not a step.
    s.height_m = r.RequiredDouble("height_m", 0.001, 0.1);
    s.length_m = r.OptionalDouble("length_m", 100.0, 0.05, 1e3);
    s.lateral = ReadLateral(r);
    r.Finish();
    steps.push_back(s);
  }
  return steps;
}

std::vector<FrictionPatchParams> ReadFrictionPatches(YamlReader& world) {
  std::vector<FrictionPatchParams> patches;
  if (!world.Has("friction_patches")) return patches;
  for (YamlReader& r : world.RequiredMapList("friction_patches")) {
    FrictionPatchParams s;
    s.x_start_m = r.RequiredDouble("x_start_m", -1e3, 1e3);
    s.x_end_m = r.RequiredDouble("x_end_m", -1e3, 1e3);
    if (!(s.x_end_m > s.x_start_m)) r.Fail("x_end_m", "must be greater than x_start_m");
    s.friction = r.RequiredDouble("friction", 0.0, 2.0);
    s.lateral = ReadLateral(r);
    r.Finish();
    patches.push_back(s);
  }
  return patches;
}

// `plant`: the simulated robot against the controller's model (sim_backend/plant.h).
void ReadPlant(YamlReader r, Scenario* s) {
  PlantMismatch& p = s->plant;
  p.payload_mass_kg = r.OptionalDouble("payload_mass_kg", 0.0, 0.0, 50.0);
  p.payload_offset_E_m = r.OptionalVector("payload_offset_m", 3, 0.0, -1.0, 1.0);
  p.base_mass_scale = r.OptionalDouble("base_mass_scale", 1.0, 0.5, 2.0);
  p.base_com_offset_B_m = r.OptionalVector("base_com_offset_m", 3, 0.0, -0.2, 0.2);
  s->joint_limits = r.OptionalBool("joint_limits", true);
  r.Finish();
}

std::vector<WrenchPulse> ReadPushes(YamlReader& root) {
  std::vector<WrenchPulse> pushes;
  if (!root.Has("pushes")) return pushes;
  for (YamlReader& r : root.RequiredMapList("pushes")) {
    WrenchPulse p;
    p.time_s = r.RequiredDouble("time_s", 0.0, 3600.0);
    p.duration_s = r.RequiredDouble("duration_s", 0.001, 10.0);
    p.force_W_n = r.RequiredVector("force_n", 3, -5000.0, 5000.0);
    p.torque_W_nm = r.OptionalVector("torque_nm", 3, 0.0, -2000.0, 2000.0);
    p.point_B_m = r.OptionalVector("point_m", 3, 0.0, -1.0, 1.0);
    r.Finish();
    pushes.push_back(p);
  }
  return pushes;
}

DoorParams ReadDoor(YamlReader d) {
  DoorParams s;
  s.hinge_xy = Eigen::Vector2d(d.RequiredDouble("hinge_x_m", -1e3, 1e3),
                               d.RequiredDouble("hinge_y_m", -1e3, 1e3));
  s.closed_yaw_rad = d.RequiredDouble("closed_yaw_rad", -7.0, 7.0);
  s.panel_length_m = d.RequiredDouble("panel_length_m", 0.1, 3.0);
  s.thickness_m = d.RequiredDouble("thickness_m", 0.005, 0.3);
  s.panel_height_m = d.RequiredDouble("panel_height_m", 0.1, 3.0);
  s.panel_bottom_z_m = d.RequiredDouble("panel_bottom_z_m", 0.0, 2.0);
  s.mass_kg = d.RequiredDouble("mass_kg", 0.1, 200.0);
  s.stiffness_nm_per_rad = d.RequiredDouble("stiffness_nm_per_rad", 0.0, 1e4);
  s.damping_nms_per_rad = d.RequiredDouble("damping_nms_per_rad", 0.0, 1e4);
  s.friction = d.RequiredDouble("friction", 0.0, 2.0);
  d.Finish();
  return s;
}

WallParams ReadWall(YamlReader w) {
  WallParams s;
  s.x_start_m = w.RequiredDouble("x_start_m", -1e3, 1e3);
  s.x_end_m = w.RequiredDouble("x_end_m", -1e3, 1e3);
  if (!(s.x_end_m > s.x_start_m)) w.Fail("x_end_m", "must be greater than x_start_m");
  s.face_y_m = w.RequiredDouble("face_y_m", -10.0, 10.0);
  if (std::abs(s.face_y_m) < 0.3)
    w.Fail("face_y_m", "the wall would stand on the path (|y| < 0.3 m)");
  s.height_m = w.RequiredDouble("height_m", 0.1, 5.0);
  s.thickness_m = w.RequiredDouble("thickness_m", 0.01, 2.0);
  s.friction = w.RequiredDouble("friction", 0.0, 2.0);
  w.Finish();
  return s;
}

// `times_at_speed_m_s` (optional): the cruise speed a mission section's times are written for,
// its phases then placed along the path at the drive's speed (docs/planner.md, "Phases placed
// along the path"); absent: the times as given (0). The drive's own range, from 0.1 m/s: at a
// slower drive the run would not reach its contact in any file's duration.
double ReadTimesAtSpeed(YamlReader& m) {
  return m.OptionalDouble("times_at_speed_m_s", 0.0, 0.1, 3.0);
}

planner::DoorPlanParams ReadDoorMission(YamlReader m) {
  planner::DoorPlanParams p;
  p.contact_time_s = m.RequiredDouble("contact_time_s", 0.0, 3600.0);
  p.contact_radius_m = m.RequiredDouble("contact_radius_m", 0.01, 3.0);
  p.height_m = m.RequiredDouble("height_m", 0.0, 2.0);
  p.push_depth_m = m.RequiredDouble("push_depth_m", 0.0, 0.1);
  p.open_angle_rad = m.RequiredDouble("open_angle_rad", 0.0, 1.6);
  p.reach_duration_s = m.RequiredDouble("reach_duration_s", 0.1, 60.0);
  p.settle_duration_s = m.RequiredDouble("settle_duration_s", 0.1, 60.0);
  p.push_duration_s = m.RequiredDouble("push_duration_s", 0.1, 60.0);
  p.slide_duration_s = m.OptionalDouble("slide_duration_s", p.slide_duration_s, 0.1, 60.0);
  p.slide_end_angle_rad = m.OptionalDouble("slide_end_angle_rad", p.open_angle_rad, 0.0, 1.6);
  if (p.slide_end_angle_rad > p.open_angle_rad) {
    m.Fail("slide_end_angle_rad", "must not exceed open_angle_rad (the slide lets the door close)");
  }
  p.release_duration_s = m.RequiredDouble("release_duration_s", 0.1, 60.0);
  p.retract_m = m.RequiredDouble("retract_m", 0.0, 1.0);
  p.retract_x_rel_m = m.RequiredDouble("retract_x_rel_m", -1.0, 1.5);
  p.times_at_speed_m_s = ReadTimesAtSpeed(m);
  // The hand's force row over the push (docs/planner.md, "Force in the contact directions").
  p.max_push_force_n = m.OptionalDouble("max_push_force_n", 0.0, 0.0, 1000.0);
  m.Finish();
  return p;
}

planner::WallPlanParams ReadWallMission(YamlReader m, Scenario* s) {
  planner::WallPlanParams p;
  p.contact_start_s = m.RequiredDouble("contact_start_s", 0.0, 3600.0);
  p.contact_end_s = m.RequiredDouble("contact_end_s", 0.0, 3600.0);
  p.lead_s = m.RequiredDouble("lead_s", 0.0, 10.0);
  p.approach_duration_s = m.RequiredDouble("approach_duration_s", 0.1, 60.0);
  p.retreat_duration_s = m.RequiredDouble("retreat_duration_s", 0.1, 60.0);
  p.x_rel_m = m.RequiredDouble("x_rel_m", -1.0, 1.5);
  p.height_m = m.RequiredDouble("height_m", 0.0, 2.0);
  p.push_depth_m = m.RequiredDouble("push_depth_m", 0.0, 0.1);
  p.stroke_amplitude_m = m.RequiredDouble("stroke_amplitude_m", 0.0, 0.5);
  p.stroke_period_s = m.RequiredDouble("stroke_period_s", 0.1, 60.0);
  p.times_at_speed_m_s = ReadTimesAtSpeed(m);
  // The hand's force row over the wash (docs/planner.md, "Force in the contact directions"),
  // and how much farther from the path the world's wall is than the plan's (negative: nearer).
  p.normal_force_n = m.OptionalDouble("normal_force_n", 0.0, 0.0, 1000.0);
  p.force_ramp_s = m.OptionalDouble("force_ramp_s", p.force_ramp_s, 0.01, 10.0);
  s->wall_face_error_m = m.OptionalDouble("face_error_m", 0.0, -0.1, 0.1);
  s->wall_force_min_n = m.RequiredDouble("normal_force_min_n", 0.0, 1e4);
  s->wall_force_max_n = m.RequiredDouble("normal_force_max_n", 0.0, 1e4);
  if (!(s->wall_force_max_n > s->wall_force_min_n)) {
    m.Fail("normal_force_max_n", "must be greater than normal_force_min_n");
  }
  m.Finish();
  return p;
}

// One sensor group: {noise_std, bias (scalar or one per component), latency_periods}.
void ReadSensorGroup(YamlReader& sensors, const std::string& key, int size, double max_error,
                     SensorErrorParams* out) {
  if (!sensors.Has(key)) return;
  YamlReader g = sensors.RequiredMap(key);
  out->noise_std = g.OptionalDouble("noise_std", 0.0, 0.0, max_error);
  if (g.Has("bias")) out->bias = g.RequiredVector("bias", size, -max_error, max_error);
  out->latency_periods = g.OptionalInt("latency_periods", 0, 0, 1000);
  g.Finish();
}

SensorModelParams ReadSensors(YamlReader s, int num_joints) {
  SensorModelParams p;
  ReadSensorGroup(s, "joint_position", num_joints, 1.0, &p.joint_position);
  ReadSensorGroup(s, "joint_velocity", num_joints, 10.0, &p.joint_velocity);
  ReadSensorGroup(s, "joint_torque", num_joints, 100.0, &p.joint_torque);
  ReadSensorGroup(s, "imu_orientation", 3, 1.0, &p.imu_orientation);
  ReadSensorGroup(s, "imu_angular_velocity", 3, 10.0, &p.imu_angular_velocity);
  ReadSensorGroup(s, "gps_position", 3, 1.0, &p.gps_position);
  ReadSensorGroup(s, "gps_velocity", 3, 10.0, &p.gps_velocity);
  p.seed = static_cast<std::uint64_t>(s.OptionalInt("seed", 1, 0, 2147483647));
  s.Finish();
  return p;
}

// TowrISIR's actuated joints (config/wbcd.yaml robot.joints): the size of a per-joint bias.
constexpr int kNumJoints = 22;

}  // namespace

planner::DoorGeometry DoorGeometryOf(const DoorParams& door) {
  planner::DoorGeometry g;
  g.hinge_xy_m = door.hinge_xy;
  g.closed_yaw_rad = door.closed_yaw_rad;
  g.panel_length_m = door.panel_length_m;
  g.thickness_m = door.thickness_m;
  return g;
}

void ApplyWorld(const Scenario& s, SimWorldParams* w) {
  w->wheel_friction = s.wheel_friction;
  w->wheel_rolling_friction = s.wheel_rolling_friction;
  w->wheel_collider = s.wheel_collider;
  w->ee_radius_m = s.ee_radius_m;
  w->ee_friction = s.ee_friction;
  w->bumps = s.bumps;
  w->slopes = s.slopes;
  w->steps = s.steps;
  w->friction_patches = s.friction_patches;
  w->plant = s.plant;
  w->joint_limits = s.joint_limits;
  w->base_pulses = s.pushes;
  w->door = s.door;
  w->wall = s.wall;
}

namespace {

// A plan whose phases were moved along the path (times_at_speed_m_s, written for another speed
// than the drive's) must end its contact inside the run: a slower drive moves it later, past the
// duration_s the file was written for. A file's own times are left alone: a run cut short on
// purpose (before the contact, to look at the drive) is the user's choice.
void CheckContactInsideTheRun(const Scenario& s, const planner::EndEffectorPlan& plan) {
  const double v_ref = s.mission == MissionKind::kDoor   ? s.door_plan.times_at_speed_m_s
                       : s.mission == MissionKind::kWall ? s.wall_plan.times_at_speed_m_s
                                                         : 0.0;
  if (!(v_ref > 0.0) || v_ref == s.drive.speed_m_s) return;
  const planner::TimeWindow w = plan.ContactWindow();
  if (w.empty() || w.end_s <= s.duration_s) return;
  char text[320];
  std::snprintf(text, sizeof text,
                ": mission %s: at drive.speed_m_s %.2f m/s the plan's contact window is "
                "%.2f-%.2f s, past duration_s %.2f s: the run needs duration_s >= %.2f s",
                ToString(s.mission), s.drive.speed_m_s, w.begin_s, w.end_s, s.duration_s, w.end_s);
  throw ConfigError(s.file + text);
}

std::unique_ptr<planner::EndEffectorPlan> MakeArmPlanUnchecked(const Scenario& s,
                                                               const planner::Path& path,
                                                               const planner::Pose& ee0_rel) {
  switch (s.mission) {
    case MissionKind::kDoor:
      if (!s.door) throw ConfigError(s.file + ": mission door needs world.door");
      return std::make_unique<planner::DoorPlan>(path, ee0_rel, DoorGeometryOf(*s.door),
                                                 s.door_plan);
    case MissionKind::kWall:
      return std::make_unique<planner::WallPlan>(path, ee0_rel, s.wall_plan);
    case MissionKind::kDrive:
      break;
  }
  return std::make_unique<planner::HoldPlan>(path, ee0_rel);
}

}  // namespace

std::unique_ptr<planner::EndEffectorPlan> MakeArmPlan(const Scenario& s, const planner::Path& path,
                                                      const planner::Pose& ee0_rel) {
  std::unique_ptr<planner::EndEffectorPlan> plan = MakeArmPlanUnchecked(s, path, ee0_rel);
  CheckContactInsideTheRun(s, *plan);
  return plan;
}

Eigen::VectorXd ActuatorBandwidths(const Scenario& s, const wbc::Model& model,
                                   const std::array<std::string, kNumWheels>& wheel_joints) {
  Eigen::VectorXd f = Eigen::VectorXd::Constant(model.num_joints(), s.leg_bandwidth_hz);
  for (int b : model.arm_bodies()) f(model.body(b).v_index - wbc::kBaseNv) = s.arm_bandwidth_hz;
  for (const std::string& name : wheel_joints) {
    const int b = model.FindJoint(name);
    if (b < 0) throw wbc::ConfigError("actuators: the model has no wheel joint " + name);
    f(model.body(b).v_index - wbc::kBaseNv) = s.wheel_bandwidth_hz;
  }
  return f;
}

const char* ToString(MissionKind kind) {
  switch (kind) {
    case MissionKind::kDrive:
      return "drive";
    case MissionKind::kDoor:
      return "door";
    case MissionKind::kWall:
      return "wall";
  }
  return "?";
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  Scenario s;
  s.file = path;
  std::vector<std::string> own;
  for (const std::string& o : overrides) {
    if (o.rfind(kConfigPrefix, 0) == 0) {
      s.config_overrides.push_back(o.substr(std::char_traits<char>::length(kConfigPrefix)));
    } else {
      own.push_back(o);
    }
  }
  // A scenario's optional keys (a payload, pushes, terrain pieces) can be set from the command
  // line; the strict reader below then refuses any created key the schema does not know.
  const YAML::Node root = LoadWithOverrides(path, own, /*create_missing=*/true);
  YamlReader r(root, path, "", nullptr);
  s.duration_s = r.RequiredDouble("duration_s", 0.001, 3600.0);
  const std::string cfg = r.RequiredString("controller_config");
  const std::filesystem::path cfg_path(cfg);
  s.controller_config = cfg_path.is_absolute()
                            ? cfg
                            : (std::filesystem::path(path).parent_path() / cfg_path).string();
  const std::string mission = r.RequiredChoice("mission", {"drive", "door", "wall"});
  s.mission = mission == "door"   ? MissionKind::kDoor
              : mission == "wall" ? MissionKind::kWall
                                  : MissionKind::kDrive;
  s.realtime = r.OptionalBool("realtime", false);
  s.reach_check = r.OptionalBool("reach_check", true);

  YamlReader drive = r.RequiredMap("drive");
  s.drive.speed_m_s = drive.RequiredDouble("speed_m_s", 0.0, 3.0);
  s.drive.accel_m_s2 = drive.RequiredDouble("accel_m_s2", 0.01, 5.0);
  drive.Finish();
  if (r.Has("planner")) {
    YamlReader planner = r.RequiredMap("planner");
    s.planner_period_s = planner.OptionalDouble("period_s", 0.0, 0.0, 1.0);
    s.extrapolate_reference = planner.OptionalBool("extrapolate", true);
    planner.Finish();
  }

  YamlReader world = r.RequiredMap("world");
  s.wheel_friction = world.RequiredDouble("wheel_friction", 0.0, 2.0);
  s.wheel_rolling_friction = world.RequiredDouble("wheel_rolling_friction", 0.0, 0.1);
  s.bumps = ReadBumps(world);
  s.slopes = ReadSlopes(world);
  s.steps = ReadSteps(world);
  s.friction_patches = ReadFrictionPatches(world);
  if (world.Has("door")) s.door = ReadDoor(world.RequiredMap("door"));
  if (world.Has("wall")) s.wall = ReadWall(world.RequiredMap("wall"));
  YamlReader ee = world.RequiredMap("end_effector");
  s.ee_radius_m = ee.RequiredDouble("radius_m", 0.005, 0.2);
  s.ee_friction = ee.RequiredDouble("friction", 0.0, 2.0);
  // A wrist force sensor for the controller's force row (docs/controller.md, "Force-regulated
  // hand contact"); without one the row feeds the commanded force forward, open loop.
  s.ee_force_sensor = ee.OptionalBool("force_sensor", true);
  ee.Finish();
  s.wheel_collider =
      world.OptionalChoice("wheel_collider", "cylinder", {"cylinder", "sphere"}) == "sphere"
          ? WheelCollider::kSphere
          : WheelCollider::kCylinder;
  world.Finish();
  if (r.Has("plant")) ReadPlant(r.RequiredMap("plant"), &s);
  s.pushes = ReadPushes(r);
  if (r.Has("sensors")) s.sensors = ReadSensors(r.RequiredMap("sensors"), kNumJoints);
  if (r.Has("actuators")) {
    YamlReader a = r.RequiredMap("actuators");
    s.leg_bandwidth_hz = a.OptionalDouble("leg_bandwidth_hz", 0.0, 0.0, 1e4);
    s.wheel_bandwidth_hz = a.OptionalDouble("wheel_bandwidth_hz", 0.0, 0.0, 1e4);
    s.arm_bandwidth_hz = a.OptionalDouble("arm_bandwidth_hz", 0.0, 0.0, 1e4);
    a.Finish();
  }

  // A mission's section is read (and checked) whenever present, so that `--set mission=drive`
  // works on door.yaml; it is required for its own mission.
  if (s.mission == MissionKind::kDoor && !s.door)
    r.Fail("mission", "mission door needs world.door");
  if (s.mission == MissionKind::kWall && !s.wall)
    r.Fail("mission", "mission wall needs world.wall");
  if (s.mission == MissionKind::kDoor || r.Has("door_mission")) {
    s.door_plan = ReadDoorMission(r.RequiredMap("door_mission"));
    s.door_plan.ee_radius_m = s.ee_radius_m;
  }
  if (s.mission == MissionKind::kWall || r.Has("wall_mission")) {
    s.wall_plan = ReadWallMission(r.RequiredMap("wall_mission"), &s);
    if (s.wall) {
      s.wall_plan.face_y_m =
          s.wall->face_y_m - (s.wall->face_y_m > 0.0 ? 1.0 : -1.0) * s.wall_face_error_m;
      s.wall_plan.wall_x_start_m = s.wall->x_start_m;
      s.wall_plan.wall_x_end_m = s.wall->x_end_m;
    }
    s.wall_plan.ee_radius_m = s.ee_radius_m;
  }
  r.Finish();
  return s;
}

std::unique_ptr<planner::Mission> MakeMissionAt(const Scenario& scenario, const wbc::Model& model,
                                                const Eigen::VectorXd& q,
                                                const std::array<int, 4>& wheel_q_index,
                                                const Eigen::VectorXd& nominal_posture,
                                                double wheel_radius_m,
                                                const std::string& end_effector_frame) {
  wbc::Workspace ws(model);
  planner::MissionStart start;
  start.p_WG0 = wbc::ComputeCenterOfMass(model, q, wbc::BodySubset::kQuadruped, &ws);
  wbc::ForwardKinematics(model, q, &ws);
  const wbc::RigidTransform X_WE0 = wbc::FramePose(model, ws, model.FindFrame(end_effector_frame));
  start.X_WE0 = planner::Pose{X_WE0.translation(), Eigen::Quaterniond(X_WE0.rotation())};
  for (int w = 0; w < 4; ++w) start.q_wheel0(w) = q(wheel_q_index[static_cast<std::size_t>(w)]);
  start.posture = nominal_posture;
  start.wheel_radius_m = wheel_radius_m;
  start.end_effector_frame = end_effector_frame;
  planner::Path path;
  path.drive = scenario.drive;
  path.p_WB0 = q.head<3>();
  const planner::Pose ee0_rel{start.X_WE0.p - path.p_WB0, start.X_WE0.R};
  return std::make_unique<planner::Mission>(model, path, start,
                                            MakeArmPlan(scenario, path, ee0_rel));
}

}  // namespace wbcd::sim
