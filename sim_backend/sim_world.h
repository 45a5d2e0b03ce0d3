#pragma once
// SimWorld: the Bullet world of TowrISIR, stepped one control period at a time.
//
// A double-precision btMultiBodyDynamicsWorld (Featherstone) with the robot built by
// MultiBodyBuilder from the same wbc::Model as the controller, a static ground plane z = 0,
// colliders on the four wheels (cylinders or spheres), a box on the base and a sphere on the end
// effector; optionally terrain bumps, a hinged door and a wall (world_objects.h). Settings, each
// against a Bullet 3.24 default that would distort the closed loop (docs/simulation.md,
// "SimWorld"):
//  - link damping 0 and coordinate velocity clamp 1e4 rad/s (defaults 0.04 and 100), set by
//    MultiBodyBuilder::Build;
//  - exactly one internal step per Step(): stepSimulation(dt, 0) (the default 1/60 s fixed
//    substep would accumulate and interpolate instead);
//  - the joint torques are re-applied before every step (Bullet clears them after each one);
//  - friction combines as the product of both objects' coefficients, so the ground gets 1.0 and
//    the wheel carries the configured coefficient (likewise rolling friction, r0 f1 + r1 f0);
//  - URDF joint damping is ignored by Bullet; joint limits, inertial errors and pushes on the base
//    are off unless asked for (SimWorldParams::joint_limits, plant, base_pulses; plant.h): by
//    default the model here is the ideal rigid robot the controller assumes;
//  - the end-effector sphere collides with the world (ground, bumps, door, wall) but never with
//    the robot's own colliders (collision groups, and Bullet's no-self-collision default).

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/robot_layout.h"
#include "sim_backend/multibody_builder.h"
#include "sim_backend/plant.h"
#include "sim_backend/terrain.h"
#include "sim_backend/world_objects.h"
#include "wbc/model.h"

class btMultiBodyConstraintSolver;
class btMultiBodyJointLimitConstraint;
class btMultiBodyLinkCollider;

namespace wbcd::sim {

class Door;
class StaticObjects;

using common::kNumWheels;  // LF RF LH RH (common/robot_layout.h)

/// Shape of the wheel colliders.
enum class WheelCollider : std::uint8_t {
  /// The URDF's collision geometry: a cylinder of wheel_radius_m and wheel_width_m about the
  /// wheel axis (line contact on flat ground).
  kCylinder,
  /// A sphere of wheel_radius_m at the wheel centre. The wheel link can only spin about its axis,
  /// so the sphere acts as a thin wheel whose contact is the true closest point on curved terrain
  /// (Bullet's exact sphere-box and sphere-plane tests instead of GJK/EPA on a cylinder). Both
  /// cross the bumps equally well in the tests (docs/simulation.md).
  kSphere,
};

/// Parameters of the world (SI units). Defaults: the URDF's collision geometry, rubber on
/// concrete.
struct SimWorldParams {
  double time_step_s = 0.001;  ///< one Step() [s]: the control period
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< [m/s^2]
  std::array<std::string, kNumWheels> wheel_joints = {
      std::string(common::kWheelJointNames[0]), std::string(common::kWheelJointNames[1]),
      std::string(common::kWheelJointNames[2]), std::string(common::kWheelJointNames[3])};
  double wheel_radius_m = 0.1;  ///< cylinder (axis = wheel joint axis) or sphere radius [m]
  double wheel_width_m = 0.05;  ///< cylinder length [m] (kCylinder only)
  WheelCollider wheel_collider = WheelCollider::kCylinder;  ///< the URDF's cylinder by default
  double wheel_friction = 0.8;          ///< Coulomb coefficient wheel-ground (ground has 1.0) [-]
  double wheel_rolling_friction = 0.0;  ///< rolling resistance coefficient [m]
  Eigen::Vector3d base_box_m = Eigen::Vector3d(0.8, 0.36, 0.18);  ///< base collider size [m]
  int solver_iterations = 10;  ///< multibody constraint solver iterations per step

  std::vector<BumpParams> bumps;    ///< terrain bumps across the path (none: flat ground)
  std::vector<SlopeParams> slopes;  ///< ramps with a plateau (terrain.h)
  std::vector<StepParams> steps;    ///< steps up (terrain.h)
  /// Wheel-terrain friction over x ranges instead of wheel_friction (terrain.h).
  std::vector<FrictionPatchParams> friction_patches;
  std::optional<DoorParams> door;  ///< a hinged door (none by default)
  std::optional<WallParams> wall;  ///< a wall beside the path (none by default)

  /// Model frame (wbc::Model::FindFrame) at whose origin the end-effector sphere is centred;
  /// empty: no end-effector collider.
  std::string ee_frame = "arm_ee";
  double ee_radius_m = 0.04;  ///< end-effector sphere radius [m] (the URDF's arm_link_6 sphere)
  double ee_friction = 0.5;   ///< its Coulomb coefficient [-] (x the other object's, see above)

  // The plant where it differs from the model (plant.h); the controller never sees these.
  PlantMismatch plant;  ///< payload at ee_frame, base mass and CoM errors (default: none)
  /// The URDF's position limits of every revolute joint with finite ones, as Bullet joint-limit
  /// constraints (unilateral, solved with the contacts). Off by default: the ideal robot.
  bool joint_limits = false;
  std::vector<WrenchPulse> base_pulses;  ///< pushes on the base (default: none)
};

/// Contact state of one wheel after the last step.
struct WheelContact {
  bool in_contact = false;
  double normal_force_n = 0.0;  ///< sum of the normal impulses / dt [N]
  double min_distance_m = 0.0;  ///< most negative contact distance (penetration < 0) [m]
};

class SimWorld {
 public:
  /// Builds the world. Throws wbc::ConfigError for a wheel joint the model lacks or a bad
  /// parameter.
  SimWorld(const wbc::Model& model, const SimWorldParams& params);
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  /// Places the robot at q (nq), v (nv) (wbc conventions, wbc/model.h), closes the door at rest
  /// and resets time to 0.
  void SetState(const Eigen::VectorXd& q, const Eigen::VectorXd& v);

  /// The true state (wbc conventions). Allocation-free when q, v are already sized.
  void GetState(Eigen::VectorXd* q, Eigen::VectorXd* v) const noexcept;

  /// Joint torques (na, model joint order) [N m] applied at every following Step().
  void SetJointTorques(const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept;

  /// One step of time_step_s: applies the stored torques (and the door's spring), steps,
  /// updates the wheel and end-effector contacts.
  void Step() noexcept;

  /// Door angle (DoorParams: 0 closed, right-handed about +z) [rad]; 0 without a door.
  double door_angle_rad() const noexcept;
  /// Door angular rate [rad/s]; 0 without a door.
  double door_rate_rad_s() const noexcept;
  /// A torque about the door hinge's +z axis added on every following step [N m] (a push for
  /// tests and scenarios; ignored without a door).
  void SetDoorExternalTorque(double tau_nm) noexcept;
  /// Height of the terrain's top surface at (x, y) [m] from a ray cast straight down on the
  /// Bullet shapes (ground, bumps, wall): what the simulator's geometry really is. Allocates (a
  /// planning and test helper, not for the tick).
  double TerrainHeight(double x_m, double y_m) const;

  /// Simulated time since SetState: steps() * time_step_s [s].
  double time_s() const { return static_cast<double>(steps_) * params_.time_step_s; }
  /// Steps since SetState.
  std::int64_t steps() const { return steps_; }
  const SimWorldParams& params() const { return params_; }
  const std::array<WheelContact, kNumWheels>& wheel_contacts() const { return contacts_; }
  /// The end-effector sphere's contact after the last step (never in contact without it).
  const EndEffectorContact& ee_contact() const { return ee_contact_; }
  const btMultiBody& multibody() const { return *mb_; }
  const wbc::Model& model() const { return model_; }

 private:
  void UpdateContacts() noexcept;
  void ApplyBasePulses() noexcept;
  void ApplyFrictionPatches() noexcept;
  void AddJointLimits();
  ContactObject Classify(const btCollisionObject* object) const noexcept;
  void AddEndEffectorCollider();

  const wbc::Model& model_;
  SimWorldParams params_;
  MultiBodyBuilder builder_;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::unique_ptr<btMultiBody> mb_;
  std::unique_ptr<btCollisionShape> ground_shape_;
  std::unique_ptr<btCollisionObject> ground_;
  std::unique_ptr<StaticObjects> statics_;  // bumps and wall
  std::unique_ptr<Door> door_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::array<btMultiBodyLinkCollider*, kNumWheels> wheel_colliders_{};
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> joint_limits_;
  std::array<int, kNumWheels> wheel_links_{};  // Bullet link index of each wheel
  const btCollisionObject* ee_collider_ = nullptr;
  EndEffectorContact ee_contact_;
  Eigen::VectorXd tau_;  // na
  std::array<WheelContact, kNumWheels> contacts_{};
  std::int64_t steps_ = 0;
};

}  // namespace wbcd::sim
