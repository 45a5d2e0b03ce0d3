#pragma once
// wbc::Controller: the null-space-based whole-body QP controller of the paper, one Update per
// control tick (architecture.md, "The controller tick"):
//
//   kinematics and dynamics once (FK, CRBA with Mquad, RNEA for C + G, contact and task
//   Jacobians with Jd qd) -> contact elimination (9-11) -> task maps (Algorithm 1, or the plain
//   maps of the weighted baseline) -> cost (19) or (23) -> constraints (24-25) -> QP (warm
//   started active set) -> torque.
//
// Configure-time errors throw wbc::ConfigError; Update is noexcept, allocates nothing and
// returns a status. A failed QP never produces garbage torque: the last good torque decays
// towards the joint damping torque, and consecutive failures are counted for the daemon.

#include <memory>
#include <vector>

#include "wbc/controller/contact_elimination.h"
#include "wbc/controller/controller_io.h"
#include "wbc/controller/controller_params.h"
#include "wbc/controller/hierarchical_qp.h"
#include "wbc/controller/nullspace_task_maps.h"
#include "wbc/controller/qp_constraints.h"
#include "wbc/controller/qp_cost.h"
#include "wbc/controller/stack_products.h"
#include "wbc/controller/tasks.h"
#include "wbc/controller/wheel_slip.h"
#include "wbc/controller/wheel_terrain.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"
#include "wbc/qp/active_set_solver.h"

namespace wbc {

/// What the controller needs beyond ControllerConfig.
struct ControllerSetup {
  ControllerConfig config;
  std::array<std::string, kNumWheels> wheel_joints = {
      std::string(wbcd::common::kWheelJointNames[0]),
      std::string(wbcd::common::kWheelJointNames[1]),
      std::string(wbcd::common::kWheelJointNames[2]),
      std::string(wbcd::common::kWheelJointNames[3])};
  double wheel_radius_m = 0.1;
  std::string end_effector_frame = "arm_ee";
  double control_period_s = 0.001;  ///< horizon of the position and velocity limit rows [s]
  double damping_nms = 20.0;        ///< joint damping of the safe torque [N m s/rad]
  /// Per tick, the fallback torque moves this fraction of the way from the last good torque to
  /// the damping torque (after a QP failure).
  double fallback_decay = 0.05;
  /// Largest |v| entry accepted as a state [rad/s, m/s]; beyond it the state is invalid.
  double max_speed = 100.0;
  qp::QpClock clock = nullptr;  ///< for the stage times and the QP budget; nullptr: none
  /// The reference implementation of the tick's linear algebra: Algorithm 1 by its printed
  /// recursion for every metric (NullspaceTaskMaps::ComputeRecursive, with the generalized-force
  /// maps it needs) and inv(M) by Eigen's Cholesky solve, as before the speed-ups of
  /// docs/benchmarks.md ("The controller tick"). The same torques within rounding at a higher
  /// cost: what tick_reference_test compares the tick with. Not a configuration key.
  bool reference_tick = false;
};

class Controller {
 public:
  /// Builds the tasks and sizes every workspace. Throws ConfigError.
  Controller(const Model& model, const ControllerSetup& setup);
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  /// One tick. Writes `out` (made by MakeOutput) and returns its status.
  ControllerStatus Update(const ControllerState& state, const ControllerReference& reference,
                          ControllerOutput* out) noexcept;

  /// Forgets what the last ticks left: the QP's warm start, the last good torque (the fallback
  /// of a failed QP) and the count of consecutive failures. Call when control starts again after
  /// a pause (the daemon's ENABLE after a fault): a count of 10 failures from before the pause
  /// would otherwise end the new phase at its first failure. noexcept, no allocation.
  void Reset() noexcept;

  /// Sized inputs and outputs for this model (allocate here, not in the tick).
  ControllerState MakeState() const;
  ControllerReference MakeReference() const;
  ControllerOutput MakeOutput() const;

  /// The safe torque: -damping * qd, clamped to the limits (na).
  void DampingTorque(const ControllerState& state, Eigen::Ref<Eigen::VectorXd> tau) const noexcept;

  const Model& model() const { return model_; }
  int num_tasks() const { return static_cast<int>(tasks_.size()); }
  const Task& task(int i) const { return *tasks_[static_cast<std::size_t>(i)]; }
  /// Row offset of task i in the stacked task vectors (K + 1 entries).
  int task_row(int i) const { return task_rows_[static_cast<std::size_t>(i)]; }
  /// The QP of the last Update as the solver saw it, in the Jacobi-scaled torques
  /// tau_qp = diag(scale) tau_s. For `hierarchical`: its constraints, with the weighted cost of
  /// the same stack (the levels' QPs are hierarchy()'s).
  const qp::QpProblem& last_problem() const { return problem_; }
  const Eigen::VectorXd& last_scale() const { return scale_; }
  /// The same QP in the torques tau_qp [N m] themselves (allocates: not for the tick). Its
  /// conditioning is the unscaled one: Ipopt takes it, the active-set solver's pivot test may not.
  qp::QpProblem LastProblemInTorques() const;
  /// Writes last_problem() as a QP instance file (docs/qp.md) with the scale in a comment, for
  /// `wbcd-qp solve`. Not for the tick: it allocates and does I/O. Throws ConfigError if the file
  /// cannot be written.
  void WriteLastQp(const std::string& path) const;
  const qp::QpDimensions& qp_dims() const { return qp_dims_; }
  /// Workspace of the last Update (kinematics, M, C + G), read-only.
  const Workspace& workspace() const { return ws_; }
  const ContactElimination& contacts() const { return contacts_; }
  /// The lexicographic QP of the `hierarchical` formulation; nullptr for the others.
  const HierarchicalQp* hierarchy() const { return hierarchy_.get(); }
  /// The terrain under the wheels as the last Update estimated it: contact normals, and the
  /// wheel angles beyond the reference's (the wheel task tracks reference.q_wheel +
  /// terrain().angle_offset(); docs/controller.md, "Terrain under the wheels").
  const WheelTerrain& terrain() const { return terrain_; }
  /// The wheels' slip as the last Update detected it, and its counts (docs/controller.md,
  /// "Margins").
  const WheelSlip& slip() const { return slip_; }
  /// The QP's constraints (the friction each wheel's pyramid was built with).
  const QpConstraints& constraints() const { return constraints_; }
  /// Contact frame of wheel k, world (columns t, b, u: rolling direction, lateral, normal).
  const Eigen::Matrix3d& contact_frame(int k) const { return R_WC_[static_cast<std::size_t>(k)]; }

 private:
  bool ValidInput(const ControllerState& state,
                  const ControllerReference& reference) const noexcept;
  bool ValidHandForce(const ControllerState& state,
                      const ControllerReference& reference) const noexcept;
  bool ComputeDynamics(const ControllerState& state) noexcept;
  void ComputeContacts(const ControllerState& state) noexcept;
  void ComputeTasks(const ControllerState& state, const ControllerReference& reference) noexcept;
  bool ComputeMapsAndCost() noexcept;
  void ScaleProblem() noexcept;
  void Fallback(const ControllerState& state, ControllerStatus status,
                ControllerOutput* out) noexcept;
  double Now() const noexcept;

  const Model& model_;
  ControllerSetup setup_;
  int nv_;
  int na_;
  std::array<int, kNumWheels> wheel_bodies_{};
  std::vector<std::unique_ptr<Task>> tasks_;
  std::vector<int> task_rows_;
  std::vector<double> task_scalar_weight_;
  Eigen::VectorXd tau_max_;

  Workspace ws_;
  Centroidal quadruped_;
  NullspaceTaskMaps::MatrixN M_inv_;
  NullspaceTaskMaps::MatrixN L_inv_;  // workspace of MassMatrixInverseLtl
  NullspaceTaskMaps::VectorN h_;
  ContactElimination::MatrixCN Jc_;
  ContactElimination::VectorC Jcd_qd_;
  std::array<Eigen::Matrix3d, kNumWheels> R_WC_{};
  std::array<bool, kNumWheels> in_contact_{};
  WheelTerrain terrain_;
  std::unique_ptr<HandForce> hand_force_;  // the end-effector task's force row (hand_force.h)
  WheelSlip slip_;
  ControllerReference reference_;  // the caller's with the terrain's wheel offsets added
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jc_wheel_;
  ContactElimination contacts_;
  NullspaceTaskMaps maps_;
  StackProducts stack_;  // the structure of J_ (weighted and hierarchical maps)
  JointSpaceCost joint_cost_;
  NullspaceTaskMaps::MatrixSN J_;
  NullspaceTaskMaps::VectorS Jd_qd_;
  NullspaceTaskMaps::VectorS xdd_ref_;
  NullspaceTaskMaps::VectorS w_diag_;
  NullspaceTaskMaps::MatrixSA A_T_;  // the maps the cost used (Algorithm 1 or plain)
  NullspaceTaskMaps::VectorS B_;
  MatrixAA H_;
  VectorA g_;

  QpConstraints constraints_;
  qp::QpDimensions qp_dims_;
  qp::QpProblem problem_;
  std::unique_ptr<qp::ActiveSetSolver> solver_;
  std::unique_ptr<HierarchicalQp> hierarchy_;  // formulation hierarchical only
  qp::QpResult result_;
  qp::ActiveSet warm_;
  bool have_warm_ = false;
  Eigen::VectorXd last_good_tau_;
  Eigen::VectorXd damping_tau_;
  Eigen::VectorXd scale_;  // Jacobi scaling of the QP variables (na)
  int consecutive_failures_ = 0;
};

}  // namespace wbc
