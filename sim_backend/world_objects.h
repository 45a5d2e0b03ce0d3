#pragma once
// The objects of the simulated worlds besides the robot and the ground plane: terrain bumps (and
// the other terrain pieces of terrain.h), a hinged door with a torsional spring, a wall, and the
// contact readout of the end-effector sphere. Parameters are plain numbers in the world frame W (z
// up, robot paths along +x), SI units; SimWorld builds the Bullet objects (world_objects.cc,
// door.cc).

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "sim_backend/terrain.h"

class btMultiBodyLinkCollider;

namespace wbcd::sim {

/// A bump across the path: a cosine ridge along x that spans |y - y_center_m| <= half_width_m,
///   z(x) = height_m / 2 (1 + cos(2 pi (x - x_center_m) / length_m)) for |x - x_center_m| <=
///   length_m / 2, and 0 outside.
/// The slope is continuous (no impact at the foot, unlike a circular arc) and the largest
/// curvature, 2 pi^2 height_m / length_m^2 [1/m], must stay below 1 / wheel radius for the wheel
/// to touch the profile at one point: 4 cm over 0.6 m gives 2.2 1/m (radius 0.46 m > 0.1 m).
struct BumpParams {
  double x_center_m = 1.0;    ///< crest position along world x [m]
  double height_m = 0.04;     ///< crest height above the ground [m], >= 0
  double length_m = 0.6;      ///< foot-to-foot length along x [m], > 0
  double half_width_m = 3.0;  ///< half extent in y about y_center_m [m], > 0
  /// Centre of the lateral extent, world y [m]: 0 spans both tracks; a one-sided bump (under one
  /// side's wheels only) has it at that track, y = +-0.25 m, with half_width_m below 0.25 m.
  double y_center_m = 0.0;

  /// The profile z(x) [m] (any y within the width).
  double Height(double x_m) const;
};

/// A door beside (or across) a path along +x: a fixed-base btMultiBody with one revolute joint
/// about world +z at the hinge and a box panel.
///
/// Angle convention: the panel's direction from the hinge (its length axis) has world yaw
/// closed_yaw_rad + angle. Angle 0 is closed; a positive angle is a right-handed rotation about
/// +z. With the default closed_yaw_rad = -pi/2 (the panel hangs from the hinge towards -y) a robot
/// driving along +x pushes the panel's free end towards +x, which is a positive angle: the door
/// opens to positive angles. (With closed_yaw_rad = +pi/2 the same push gives negative angles.)
///
/// A virtual torsional spring and damper act at the axis on every step:
///   tau = -stiffness_nm_per_rad angle - damping_nms_per_rad rate   [N m]
/// so a constant opening torque T holds the door at angle T / stiffness_nm_per_rad.
struct DoorParams {
  Eigen::Vector2d hinge_xy = Eigen::Vector2d(1.5, 0.8);  ///< hinge axis position (x, y) in W [m]
  double closed_yaw_rad = -std::numbers::pi / 2.0;       ///< panel direction when closed [rad]
  double panel_length_m = 0.8;                           ///< hinge to free edge [m], > 0
  double panel_height_m = 1.0;                           ///< [m], > 0
  double thickness_m = 0.04;           ///< [m], > 0; the panel is centred on its length axis
  double panel_bottom_z_m = 0.05;      ///< bottom edge height [m], >= 0
  double mass_kg = 10.0;               ///< uniform box [kg], > 0
  double stiffness_nm_per_rad = 20.0;  ///< spring at the hinge [N m/rad], >= 0
  double damping_nms_per_rad = 5.0;    ///< damper at the hinge [N m s/rad], >= 0
  double friction = 0.5;               ///< Coulomb coefficient of the panel [-], >= 0

  /// Unit direction (x, y) in W from the hinge along the panel at `angle_rad`.
  Eigen::Vector2d PanelDirection(double angle_rad) const;
  /// Unit normal (x, y) in W of the panel face that a +x push meets first at `angle_rad`:
  /// the panel direction turned by -pi/2 (for the default closed yaw: -x when closed).
  Eigen::Vector2d PushFaceNormal(double angle_rad) const;
  /// Height of the panel's centre [m].
  double center_z_m() const { return panel_bottom_z_m + 0.5 * panel_height_m; }
};

/// A static box wall beside the path, its face (the side the robot sees) the plane y = face_y_m
/// between x_start_m and x_end_m. The box extends from the face away from y = 0 by thickness_m
/// (towards +y if face_y_m > 0, towards -y if face_y_m < 0), from z = 0 to height_m.
struct WallParams {
  double x_start_m = 1.0;    ///< [m]
  double x_end_m = 3.0;      ///< [m], > x_start_m
  double face_y_m = 0.6;     ///< face plane [m], != 0
  double thickness_m = 0.2;  ///< [m], > 0
  double height_m = 1.5;     ///< [m], > 0
  double friction = 0.5;     ///< Coulomb coefficient [-], >= 0

  /// Unit outward normal of the face, towards y = 0: (0, -sign(face_y_m), 0).
  Eigen::Vector3d FaceNormal() const;
};

/// What a contact touches.
enum class ContactObject : std::uint8_t { kNone, kGround, kBump, kDoor, kWall };

const char* ToString(ContactObject object);

/// Contact of the end-effector sphere after the last step.
struct EndEffectorContact {
  bool in_contact = false;
  double normal_force_n = 0.0;  ///< sum of the normal impulses / dt [N]
  /// Total contact force on the end effector, world frame [N]: normal plus friction (the solver's
  /// lateral impulses along its friction directions) / dt.
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();
  /// The object carrying the largest normal force (kNone without contact).
  ContactObject object = ContactObject::kNone;
};

/// Throws wbc::ConfigError naming the parameter (prefix `what`, e.g. "bumps[1]") if a value is
/// out of range or not finite.
void Validate(const BumpParams& p, const std::string& what);
void Validate(const DoorParams& p, const std::string& what);
void Validate(const WallParams& p, const std::string& what);

/// Bullet's static objects of a world: the terrain (a row of boxes per bump, world_objects.cc; a
/// box per slope's ramp and plateau and per step) and the wall. Owns the shapes; the caller adds
/// the objects to its world. Each object's user index is its ContactObject (every terrain piece
/// is a kBump).
class StaticObjects {
 public:
  StaticObjects(const std::vector<BumpParams>& bumps, const std::vector<SlopeParams>& slopes,
                const std::vector<StepParams>& steps, const WallParams* wall);
  ~StaticObjects();
  StaticObjects(const StaticObjects&) = delete;
  StaticObjects& operator=(const StaticObjects&) = delete;

  /// Every terrain box: bumps, slopes, steps.
  const std::vector<std::unique_ptr<btCollisionObject>>& bumps() const { return bumps_; }
  btCollisionObject* wall() const { return wall_.get(); }

 private:
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> bumps_;
  std::unique_ptr<btCollisionObject> wall_;

  // A terrain box whose top face is the chord from (xa, za) to (xb, zb) in the x-z plane
  // (dx = xb - xa, passed as computed by the caller), reaching `depth` below it, over `lateral`.
  void AddTerrainBox(double xa, double za, double xb, double zb, double dx, double depth,
                     const LateralExtent& lateral);
};

}  // namespace wbcd::sim
