#pragma once
// wbc::Model: the immutable kinematic tree of a floating-base robot, built once from a URDF.
//
// Conventions (fixed here, relied on by every algorithm; docs/robot-model.md):
//  - Body 0 is the floating base (the URDF root link). Bodies are numbered so that a parent
//    always has a smaller index than its children, and the bodies' order is the order of their
//    joints' velocities: body i >= 1 moves with v(v_index), v_index = 5 + i.
//  - Joint order = the order in which the URDF declares its movable joints. For TowrISIR it is
//    base, legs LF RF LH RH by HAA HFE KFE, wheels LF RF LH RH, arm 1..6 (config/towrisir.urdf).
//    A URDF whose declaration order is not topological (a joint before its parent's) is refused.
//  - Configuration q (nq = 7 + number of joints): [p_WB (3) [m]; quaternion of R_WB as x y z w (4);
//    joint positions [rad]].  Velocity v (nv = 6 + joints): [w_WB_B (3) [rad/s]; v_WBo_B (3) [m/s];
//    joint rates], the base twist in the base frame B, angular part first (Featherstone).
//  - Fixed URDF joints are merged: the child's inertia is lumped into its parent and the child
//    becomes a Frame (e.g. the end effector).
//  - Each body's frame is its joint frame (the URDF child-link frame), not its centre of mass.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "wbc/spatial/rigid_transform.h"
#include "wbc/spatial/spatial_inertia.h"

namespace wbc {

/// Entries of q before the joints (p_WB, then the quaternion x y z w) and of v before the joint
/// rates (the base twist w_WB_B, v_WBo_B): the joint i is q(kBaseNq + i), v(kBaseNv + i).
inline constexpr int kBaseNq = 7;
inline constexpr int kBaseNv = 6;

enum class JointType : std::uint8_t {
  kFloating,    ///< the root body's 6-DOF joint to the world
  kRevolute,    ///< 1 DOF about `axis`, with position limits
  kContinuous,  ///< 1 DOF about `axis`, no position limits (wheels)
  kPrismatic,   ///< 1 DOF along `axis`
};

const char* ToString(JointType type);

/// Limits of one joint, in its own units: rad, rad/s, N m for rotary joints (m, m/s, N for
/// prismatic). Continuous joints have lower = -inf, upper = +inf.
struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();
  double effort = std::numeric_limits<double>::infinity();
};

/// Which part of the robot a body belongs to. The quadruped set (base and legs with wheels) is
/// the body subset of the paper's eq. (4) Mquad; the arm set is everything else.
enum class BodyGroup : std::uint8_t { kQuadruped, kArm };

struct Body {
  std::string name;        ///< URDF link name
  int parent = -1;         ///< index of the parent body, -1 for the base
  std::string joint_name;  ///< URDF joint that moves this body ("" for the base)
  JointType joint_type = JointType::kFloating;
  RigidTransform X_PJ;  ///< joint frame in the parent's frame (at q = 0 the body frame)
  Eigen::Vector3d axis_B = Eigen::Vector3d::UnitZ();  ///< unit joint axis in the body frame
  SpatialInertia inertia;  ///< lumped with merged fixed children, in the body frame
  int q_index = 0;         ///< first coordinate of this joint in q
  int v_index = 0;         ///< first coordinate of this joint in v
  JointLimits limits;      ///< unset (infinite) for the floating base
  BodyGroup group = BodyGroup::kQuadruped;
  int urdf_line = 0;  ///< line of the <link> element, for error messages
};

/// A named frame fixed to a body (merged fixed-joint links such as the end effector).
struct Frame {
  std::string name;
  int body = 0;         ///< body index
  RigidTransform X_BF;  ///< pose of the frame in the body frame
};

class Model {
 public:
  /// Loads a URDF file. Throws ConfigError naming the file, the line and the element for:
  /// a missing file, broken XML, no single root, an unsupported joint type, a missing or
  /// non-positive mass, an inertia that is not positive definite or violates the triangle
  /// inequality, a limit with lower > upper, a declaration order that is not topological.
  /// \param arm_root_joint the joint whose subtree is the arm group ("" = no arm group).
  static Model FromUrdfFile(const std::string& path, const std::string& arm_root_joint = "arm_1");
  /// As FromUrdfFile for XML text; `source_name` is used in error messages.
  static Model FromUrdfString(const std::string& xml, const std::string& source_name,
                              const std::string& arm_root_joint = "arm_1");

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  int nq() const { return nq_; }
  int nv() const { return nv_; }
  /// Number of actuated joints (every joint but the floating base): nv - 6.
  int num_joints() const { return nv_ - 6; }

  const std::vector<Body>& bodies() const { return bodies_; }
  const Body& body(int index) const { return bodies_.at(static_cast<std::size_t>(index)); }
  const std::vector<Frame>& frames() const { return frames_; }

  /// Index of the body named `name` or of the body moved by the joint `name`; -1 if none.
  int FindBody(const std::string& name) const;
  int FindJoint(const std::string& joint_name) const;
  /// Index of a frame; -1 if none.
  int FindFrame(const std::string& name) const;

  /// Joint names in velocity order (without the floating base).
  std::vector<std::string> JointNames() const;

  /// Bodies of each group, ascending; the quadruped set includes the base.
  const std::vector<int>& quadruped_bodies() const { return quadruped_bodies_; }
  const std::vector<int>& arm_bodies() const { return arm_bodies_; }

  double total_mass() const { return total_mass_; }
  double quadruped_mass() const { return quadruped_mass_; }

  /// Position limits of the joints in velocity order (lower, upper) and rate and effort limits.
  Eigen::VectorXd JointLowerLimits() const;
  Eigen::VectorXd JointUpperLimits() const;
  Eigen::VectorXd JointVelocityLimits() const;
  Eigen::VectorXd JointEffortLimits() const;

  /// The configuration with the base at the origin, identity orientation, joints at zero.
  Eigen::VectorXd NeutralConfiguration() const;

 private:
  friend class UrdfLoader;
  Model() = default;
  void Finalize();

  std::string name_;
  std::string source_;
  std::vector<Body> bodies_;
  std::vector<Frame> frames_;
  std::vector<int> quadruped_bodies_;
  std::vector<int> arm_bodies_;
  int nq_ = kBaseNq;
  int nv_ = kBaseNv;
  double total_mass_ = 0.0;
  double quadruped_mass_ = 0.0;
};

}  // namespace wbc
