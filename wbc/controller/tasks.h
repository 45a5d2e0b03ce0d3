#pragma once
// The tasks of the stack (Belhadj et al., eq. (12)-(16) and (26)-(31); docs/controller.md,
// "Equations → code → tests"). Each task is a small class sized
// at configure that writes, for the current kinematics, its Jacobian J (m x nv), its Jd qd (m)
// and its reference acceleration xdd* (m) with the impedance of the paper built in:
//
//   com              6  [base angular velocity (base axes); CoM (world)] eq. (26): the
//                       angular rows hold the base orientation (PD), or with `angular:
//                       momentum` damp the quadruped's average angular velocity (the
//                       paper's rows, D only); the linear part is a PD on the CoM position
//                       with the planner's velocity and acceleration
//   wheels           4  wheel joint accelerations, LF RF LH RH          eq. (27), joint space
//   end_effector     6  [angular; linear] of the end-effector frame,    eq. (29), as a
//                       world axes                                      Cartesian impedance;
//                       with a force row (hand_force.h) the linear demand along its axis
//                       is the force loop's
//   base_orientation 3  angular acceleration of the base, world axes    eq. (30)
//   suspension       4  x of each wheel centre relative to the base,    eq. (31)
//                       base axes
//   posture          joint accelerations of the joints with position    lowest priority
//                    limits (wheels excluded; gains given per joint)
//
// Rows are angular first wherever a task has both (Featherstone's convention), and the gains of
// config/wbcd.yaml follow the same order. Orientation errors are the rotation vector of
// R_ref R' (world axes).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "wbc/controller/controller_io.h"
#include "wbc/controller/controller_params.h"
#include "wbc/controller/hand_force.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbc {

/// Everything a task may read in a tick (the kinematics are current for `state`).
struct TaskContext {
  const Model& model;
  const Workspace& ws;
  const Centroidal& quadruped;
  const ControllerState& state;
  const ControllerReference& reference;
  /// The hand's force row (hand_force.h), current for this tick; nullptr: none.
  const HandForce* hand_force = nullptr;
};

class Task {
 public:
  virtual ~Task() = default;
  Task(const Task&) = delete;
  Task& operator=(const Task&) = delete;

  const std::string& name() const { return config_.name; }
  const std::string& type() const { return config_.type; }
  int dim() const { return dim_; }
  const Eigen::VectorXd& weight() const { return config_.weight; }

  /// Writes J (dim x nv), Jd qd (dim) and xdd* (dim). No allocation, no exception.
  virtual void Compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J,
                       Eigen::Ref<Eigen::VectorXd> Jd_qd,
                       Eigen::Ref<Eigen::VectorXd> xdd_ref) noexcept = 0;

  /// The task's position-level error of the last Compute (dim; zero rows where the task has
  /// only a velocity reference) [m or rad].
  const Eigen::VectorXd& error() const { return error_; }

 protected:
  Task(const TaskConfig& config, int dim);
  /// xdd* = feed-forward + kp e + kd ed, row by row.
  void Impedance(const Eigen::Ref<const Eigen::VectorXd>& feedforward,
                 const Eigen::Ref<const Eigen::VectorXd>& e,
                 const Eigen::Ref<const Eigen::VectorXd>& ed,
                 Eigen::Ref<Eigen::VectorXd> xdd_ref) const noexcept;

  TaskConfig config_;
  int dim_;
  Eigen::VectorXd error_;
};

/// The wheels task's P term acts on the angle error clamped to this [rad] (its reported error
/// is not clamped). With the shipped kp of 625 1/s^2 (kd 50 1/s: critically damped, time
/// constant 2 / kd = 40 ms) that is at most 62.5 rad/s^2 (6 m/s^2 at the rim), below the
/// reference governor's wheel_max_demand_rad_s2 of 100: an angle lost by slipping, which the
/// wheel can only win back by moving the robot against the CoM task, asks for a bounded
/// acceleration (docs/controller.md, "Terrain under the wheels").
inline constexpr double kWheelMaxAngleErrorRad = 0.1;

/// What the tasks need to know of the robot beyond the model.
struct TaskRobotInfo {
  std::array<int, kNumWheels> wheel_bodies{};  ///< body index of each wheel, LF RF LH RH
  int end_effector_frame = -1;                 ///< index into Model::frames()
};

/// Builds one task from its configuration. Throws ConfigError for an unknown or unsupported
/// type, or gains of the wrong size.
std::unique_ptr<Task> MakeTask(const Model& model, const TaskRobotInfo& robot,
                               const TaskConfig& config);

/// Rotation vector of R_a R_b' [rad]: the rotation that takes b to a, world axes.
Eigen::Vector3d RotationError(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) noexcept;

}  // namespace wbc
