#include "sim_backend/world_objects.h"

#include <BulletCollision/CollisionShapes/btBoxShape.h>

#include <algorithm>
#include <cmath>

#include "wbc/errors.h"

namespace wbcd::sim {

namespace {

// Heightfield sample spacing along x [m]: the chord error of the cosine is
// height * (2 pi / length)^2 * spacing^2 / 16, 3e-5 m for 4 cm over 0.6 m.
constexpr double kBumpSampleSpacing = 0.01;

[[noreturn]] void Fail(const std::string& what, const char* name, const char* expected) {
  throw wbc::ConfigError("sim world: " + what + "." + name + " must be " + expected);
}

void CheckPositive(double value, const std::string& what, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) Fail(what, name, "positive and finite");
}

void CheckNonNegative(double value, const std::string& what, const char* name) {
  if (!(value >= 0.0) || !std::isfinite(value)) Fail(what, name, ">= 0 and finite");
}

void CheckFinite(double value, const std::string& what, const char* name) {
  if (!std::isfinite(value)) Fail(what, name, "finite");
}

}  // namespace

double BumpParams::Height(double x_m) const {
  const double u = (x_m - x_center_m) / length_m;
  if (std::abs(u) > 0.5) return 0.0;
  return 0.5 * height_m * (1.0 + std::cos(2.0 * std::numbers::pi * u));
}

Eigen::Vector2d DoorParams::PanelDirection(double angle_rad) const {
  const double yaw = closed_yaw_rad + angle_rad;
  return Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
}

Eigen::Vector2d DoorParams::PushFaceNormal(double angle_rad) const {
  const Eigen::Vector2d d = PanelDirection(angle_rad);
  return Eigen::Vector2d(d.y(), -d.x());
}

Eigen::Vector3d WallParams::FaceNormal() const {
  return Eigen::Vector3d(0.0, face_y_m > 0.0 ? -1.0 : 1.0, 0.0);
}

const char* ToString(ContactObject object) {
  switch (object) {
    case ContactObject::kNone:
      return "none";
    case ContactObject::kGround:
      return "ground";
    case ContactObject::kBump:
      return "bump";
    case ContactObject::kDoor:
      return "door";
    case ContactObject::kWall:
      return "wall";
  }
  return "?";
}

void Validate(const BumpParams& p, const std::string& what) {
  CheckFinite(p.x_center_m, what, "x_center_m");
  CheckNonNegative(p.height_m, what, "height_m");
  CheckPositive(p.length_m, what, "length_m");
  CheckPositive(p.half_width_m, what, "half_width_m");
  CheckFinite(p.y_center_m, what, "y_center_m");
}

void Validate(const DoorParams& p, const std::string& what) {
  CheckFinite(p.hinge_xy.x(), what, "hinge_xy.x");
  CheckFinite(p.hinge_xy.y(), what, "hinge_xy.y");
  CheckFinite(p.closed_yaw_rad, what, "closed_yaw_rad");
  CheckPositive(p.panel_length_m, what, "panel_length_m");
  CheckPositive(p.panel_height_m, what, "panel_height_m");
  CheckPositive(p.thickness_m, what, "thickness_m");
  CheckNonNegative(p.panel_bottom_z_m, what, "panel_bottom_z_m");
  CheckPositive(p.mass_kg, what, "mass_kg");
  CheckNonNegative(p.stiffness_nm_per_rad, what, "stiffness_nm_per_rad");
  CheckNonNegative(p.damping_nms_per_rad, what, "damping_nms_per_rad");
  CheckNonNegative(p.friction, what, "friction");
}

void Validate(const WallParams& p, const std::string& what) {
  CheckFinite(p.x_start_m, what, "x_start_m");
  CheckFinite(p.x_end_m, what, "x_end_m");
  if (!(p.x_end_m > p.x_start_m)) Fail(what, "x_end_m", "> x_start_m");
  CheckFinite(p.face_y_m, what, "face_y_m");
  if (p.face_y_m == 0.0) Fail(what, "face_y_m", "non-zero (its sign says the side)");
  CheckPositive(p.thickness_m, what, "thickness_m");
  CheckPositive(p.height_m, what, "height_m");
  CheckNonNegative(p.friction, what, "friction");
}

void StaticObjects::AddTerrainBox(double xa, double za, double xb, double zb, double dx,
                                  double depth, const LateralExtent& lateral) {
  const double chord = std::hypot(dx, zb - za);
  const double slope = std::atan2(zb - za, dx);  // rotation about -y lifts +x: pitch -slope
  auto shape =
      std::make_unique<btBoxShape>(btVector3(0.5 * chord, lateral.half_width_m, 0.5 * depth));
  shape->setMargin(0.0);
  // Box centre: the chord's midpoint moved down by half the depth along the chord's normal.
  const Eigen::Vector2d normal(-std::sin(slope), std::cos(slope));
  const Eigen::Vector2d mid(0.5 * (xa + xb), 0.5 * (za + zb));
  const Eigen::Vector2d centre = mid - 0.5 * depth * normal;
  auto object = std::make_unique<btCollisionObject>();
  object->setCollisionShape(shape.get());
  object->setWorldTransform(btTransform(btQuaternion(btVector3(0, 1, 0), -slope),
                                        btVector3(centre.x(), lateral.y_center_m, centre.y())));
  // Ground friction 1.0: the product rule leaves the wheel's coefficient (sim_world.h).
  object->setFriction(1.0);
  object->setRollingFriction(0.0);
  object->setUserIndex(static_cast<int>(ContactObject::kBump));
  shapes_.push_back(std::move(shape));
  bumps_.push_back(std::move(object));
}

StaticObjects::StaticObjects(const std::vector<BumpParams>& bumps,
                             const std::vector<SlopeParams>& slopes,
                             const std::vector<StepParams>& steps, const WallParams* wall) {
  for (const BumpParams& b : bumps) {
    if (b.height_m == 0.0) continue;  // flat: the ground plane is already there
    // The profile as a polyline of chords, each the top face of its own box (margin 0, so edges
    // are sharp and the top face is exactly the chord) that reaches below the ground; its other
    // faces are buried under the neighbours and the ground. One collision object per chord gives
    // each wheel-chord pair its own persistent manifold. A single heightfield (one shared
    // manifold of four points for all its triangles) was tried first: stale points of the
    // neighbouring triangles evicted the load-carrying one at every triangle edge, and the
    // wheel's normal force dropped to a third for one step and doubled the next.
    const int n = std::max(2, static_cast<int>(std::ceil(b.length_m / kBumpSampleSpacing)));
    const double dx = b.length_m / n;
    const double x0 = b.x_center_m - 0.5 * b.length_m;
    const double depth = b.height_m + 0.1;  // below z = 0 everywhere
    const LateralExtent lateral{b.y_center_m, b.half_width_m};
    for (int i = 0; i < n; ++i) {
      const double xa = x0 + i * dx, xb = xa + dx;
      AddTerrainBox(xa, b.Height(xa), xb, b.Height(xb), dx, depth, lateral);
    }
  }
  // A slope: one box for the ramp (its lower end face is buried under the ground, its upper one
  // under the plateau) and one for the plateau, both with the same chord-top construction.
  for (const SlopeParams& s : slopes) {
    const double h = s.top_height_m();
    const double x_top = s.x_start_m + s.length_m;
    AddTerrainBox(s.x_start_m, 0.0, x_top, h, s.length_m, h + 0.1, s.lateral);
    if (s.plateau_length_m > 0.0) {
      AddTerrainBox(x_top, h, x_top + s.plateau_length_m, h, s.plateau_length_m, h + 0.1,
                    s.lateral);
    }
  }
  for (const StepParams& s : steps) {
    AddTerrainBox(s.x_m, s.height_m, s.x_m + s.length_m, s.height_m, s.length_m, s.height_m + 0.1,
                  s.lateral);
  }
  if (wall != nullptr) {
    const WallParams& w = *wall;
    const double side = w.face_y_m > 0.0 ? 1.0 : -1.0;
    auto shape = std::make_unique<btBoxShape>(
        btVector3(0.5 * (w.x_end_m - w.x_start_m), 0.5 * w.thickness_m, 0.5 * w.height_m));
    // The margin sits inside the half extents (see door.cc): at most a quarter of the thinnest.
    shape->setMargin(std::min(
        shape->getMargin(), 0.25 * std::min({w.thickness_m, w.height_m, w.x_end_m - w.x_start_m})));
    wall_ = std::make_unique<btCollisionObject>();
    wall_->setCollisionShape(shape.get());
    wall_->setWorldTransform(
        btTransform(btQuaternion::getIdentity(),
                    btVector3(0.5 * (w.x_start_m + w.x_end_m),
                              w.face_y_m + side * 0.5 * w.thickness_m, 0.5 * w.height_m)));
    wall_->setFriction(w.friction);
    wall_->setUserIndex(static_cast<int>(ContactObject::kWall));
    wall_->setRollingFriction(0.0);
    shapes_.push_back(std::move(shape));
  }
}

StaticObjects::~StaticObjects() = default;

}  // namespace wbcd::sim
