#pragma once
// The arm's target over a mission: the world pose of the end-effector frame E at every time,
// made of phases joined by minimum-jerk blends. A plan gives poses only; Mission takes the
// velocities and accelerations by central differences, so a plan has to be smooth, not to
// differentiate itself.
//
// Every plan is written relative to the planned base path (drive_profile.h): a pose "in the path
// frame" moves with the planned base (world axes, origin at the planned base position), a pose
// "in the world" stays where it is while the robot drives past (a door, a wall).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "planner/drive_profile.h"
#include "planner/pose.h"
#include "wbc/controller/controller_io.h"

namespace wbcd::planner {

/// The planned base path: p_WB(t) = p_WB0 + (x(t), 0, 0), orientation constant (world axes).
struct Path {
  DriveProfile drive;
  Eigen::Vector3d p_WB0 = Eigen::Vector3d::Zero();  ///< initial base position [m]
  Eigen::Vector3d BaseAt(double t) const { return p_WB0 + Eigen::Vector3d(drive.x(t), 0.0, 0.0); }
  /// A pose given relative to the planned base (world axes) as a world pose at t.
  Pose ToWorld(const Pose& relative, double t) const {
    return Pose{BaseAt(t) + relative.p, relative.R};
  }
};

/// A time interval [begin_s, end_s); empty when begin_s >= end_s.
struct TimeWindow {
  double begin_s = 0.0;
  double end_s = 0.0;
  bool Contains(double t) const { return t >= begin_s && t < end_s; }
  bool empty() const { return begin_s >= end_s; }
};

/// What the hand's force row is asked for at a time (wbc::ControllerReference's hand_force_*
/// fields; docs/planner.md, "Force in the contact directions"): the direction the hand pushes
/// along (world, unit) and the push [N]. kNone: motion control in every direction.
struct HandForceCommand {
  wbc::HandForceMode mode = wbc::HandForceMode::kNone;
  Eigen::Vector3d axis_W = Eigen::Vector3d::Zero();
  double force_n = 0.0;
};

class EndEffectorPlan {
 public:
  virtual ~EndEffectorPlan() = default;
  /// World pose of E at t [s].
  virtual Pose At(double t) const noexcept = 0;
  /// Index into PhaseNames() of the phase at t.
  virtual int PhaseAt(double t) const noexcept = 0;
  virtual std::vector<std::string> PhaseNames() const = 0;
  /// The phase in which the end effector should touch the environment (for the metrics);
  /// empty for a plan without contact.
  virtual TimeWindow ContactWindow() const = 0;
  /// The force row at t (none by default: a plan of poses only).
  virtual HandForceCommand ForceAt(double) const noexcept { return {}; }
};

/// The drive mission's arm: the initial pose carried along the path.
class HoldPlan final : public EndEffectorPlan {
 public:
  /// `ee0_rel`: the initial end-effector pose relative to the initial base position.
  HoldPlan(const Path& path, const Pose& ee0_rel) : path_(path), ee0_rel_(ee0_rel) {}
  Pose At(double t) const noexcept override { return path_.ToWorld(ee0_rel_, t); }
  int PhaseAt(double) const noexcept override { return 0; }
  std::vector<std::string> PhaseNames() const override { return {"drive"}; }
  TimeWindow ContactWindow() const override { return {}; }

 private:
  Path path_;
  Pose ee0_rel_;
};

}  // namespace wbcd::planner
