#pragma once
// Scenario files of wbcd-sim (config/scenarios/*.yaml; schema in docs/simulation.md), read with
// the strict YamlReader: unknown keys, missing keys, wrong types and out-of-range values are
// errors naming file:line:key.
//
// `--set key.path=value` overrides (common/yaml_overrides.h) go through the same validation. A
// key starting with `config.` overrides the controller configuration the scenario names (e.g.
// `--set config.controller.formulation=weighted`; keys it lacks are refused); any other key the
// scenario file, where list entries (`world.bumps[1].height_m`) and keys the file leaves out
// (`plant.payload_mass_kg`) can be set too.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planner/door_plan.h"
#include "planner/drive_profile.h"
#include "planner/end_effector_plan.h"
#include "planner/mission.h"
#include "planner/wall_plan.h"
#include "sim_backend/sensor_model.h"
#include "sim_backend/sim_world.h"
#include "wbc/model.h"

namespace wbcd::sim {

enum class MissionKind { kDrive, kDoor, kWall };
const char* ToString(MissionKind kind);

/// The planner's view of the simulated door (its plan needs only where the panel is): the one
/// conversion between the two descriptions.
planner::DoorGeometry DoorGeometryOf(const DoorParams& door);

struct Scenario {
  std::string file;               ///< the scenario file
  double duration_s = 0.0;        ///< simulated time [s]
  std::string controller_config;  ///< wbcd.yaml path, resolved against the scenario's folder
  std::vector<std::string> config_overrides;  ///< --set config.* without the prefix
  MissionKind mission = MissionKind::kDrive;
  bool realtime = false;  ///< pace the loop to the wall clock (else lockstep, as fast as possible)
  /// `reach_check` (optional, default true): sample the arm's plan with the IK before the run
  /// and refuse one the arm cannot reach (docs/planner.md, "Reach check"). false runs such a plan
  /// on purpose: the priority benchmark's reach beyond the workspace (docs/results.md).
  bool reach_check = true;
  planner::DriveProfile drive;
  /// `planner` (optional): the planner's period [s] (0, the default: every tick) and whether
  /// each tick's reference is the last sample carried forward by its age (true, as the daemon
  /// does) or held (docs/simulation.md, "Planner period").
  double planner_period_s = 0.0;
  bool extrapolate_reference = true;
  // world
  double wheel_friction = 0.8;          ///< Coulomb coefficient wheel-ground [-]
  double wheel_rolling_friction = 0.0;  ///< [m]
  // The world objects in the simulator's own terms (sim_backend/world_objects.h, terrain.h):
  // every key of world.door and world.wall and the shape of every terrain piece is required; the
  // optional ones (a piece's lateral extent, a slope's plateau, a step's length) take the
  // defaults of docs/simulation.md, the structs' own.
  std::vector<BumpParams> bumps;
  std::vector<SlopeParams> slopes;                    ///< world.slopes (optional)
  std::vector<StepParams> steps;                      ///< world.steps (optional)
  std::vector<FrictionPatchParams> friction_patches;  ///< world.friction_patches (optional)
  std::optional<DoorParams> door;
  std::optional<WallParams> wall;
  double ee_radius_m = 0.04;    ///< the end effector's sphere collider [m]
  double ee_friction = 0.3;     ///< its Coulomb coefficient [-]
  bool ee_force_sensor = true;  ///< world.end_effector.force_sensor: the hand's force measured
  WheelCollider wheel_collider = WheelCollider::kCylinder;  ///< world.wheel_collider
  /// `sensors` (optional): noise, bias and latency per group; absent = the paper's ideal sensors.
  SensorModelParams sensors;
  /// `actuators` (optional): first-order torque bandwidths [Hz] of the hydraulic legs, the wheel
  /// motors and the arm; 0 (the default) = the paper's ideal actuators.
  double leg_bandwidth_hz = 0.0;
  double wheel_bandwidth_hz = 0.0;
  double arm_bandwidth_hz = 0.0;
  /// `plant` (optional): the simulated robot's errors against the controller's model, and its
  /// joint limits (docs/simulation.md, "The plant").
  PlantMismatch plant;
  bool joint_limits = true;         ///< plant.joint_limits: the URDF's stops in the simulated robot
  std::vector<WrenchPulse> pushes;  ///< `pushes` (optional): wrench pulses on the base
  // missions
  planner::DoorPlanParams door_plan;  ///< mission: door
  planner::WallPlanParams wall_plan;  ///< mission: wall
  double wall_force_min_n = 0.0;      ///< contact counts when the normal force is in this band
  double wall_force_max_n = 0.0;      ///< [N]
  /// wall_mission.face_error_m: the world's wall is this much farther from the path than the
  /// plan's (negative: nearer) [m]; the plan is built for the wall it believes in.
  double wall_face_error_m = 0.0;
};

/// Loads `path` with the `overrides` ("a.b=value") applied. Throws wbc::ConfigError.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides);

/// The scenario's world in the simulator's terms (the robot-specific fields, such as the time
/// step and the wheel radius, are left to the caller).
void ApplyWorld(const Scenario& scenario, SimWorldParams* world);

/// The arm's plan of the scenario's mission (DoorPlan, WallPlan, or HoldPlan for the drive) on
/// the planned path, from the initial end-effector pose relative to the initial base position:
/// the one plan wbcd-sim, wbcd-planner and wbcd-log build. Throws wbc::ConfigError, also for a
/// plan whose phases were moved along the path (times_at_speed_m_s other than the drive's speed)
/// and whose contact window then ends after duration_s, naming the duration the run needs.
std::unique_ptr<planner::EndEffectorPlan> MakeArmPlan(const Scenario& scenario,
                                                      const planner::Path& path,
                                                      const planner::Pose& ee0_rel);

/// The scenario's mission from the robot's configuration `q` (nq: base position, quaternion
/// x y z w, joints in model order) as it stands now: CoM, end-effector pose and wheel angles
/// taken there, the arm's plan from MakeArmPlan. What wbcd-planner builds from the daemon's first
/// robot_state_t. `wheel_q_index` gives the q index of each wheel LF RF LH RH. Throws
/// wbc::ConfigError.
std::unique_ptr<planner::Mission> MakeMissionAt(const Scenario& scenario, const wbc::Model& model,
                                                const Eigen::VectorXd& q,
                                                const std::array<int, 4>& wheel_q_index,
                                                const Eigen::VectorXd& nominal_posture,
                                                double wheel_radius_m,
                                                const std::string& end_effector_frame);

/// The actuator bandwidth of every joint (na, model order) [Hz]: wheels (`wheel_joints`), arm
/// (model.arm_bodies()), legs (the rest).
Eigen::VectorXd ActuatorBandwidths(const Scenario& scenario, const wbc::Model& model,
                                   const std::array<std::string, kNumWheels>& wheel_joints);

}  // namespace wbcd::sim
