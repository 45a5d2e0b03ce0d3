#include "wbc/controller/controller.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/mass_matrix_ltl.h"
#include "wbc/dynamics/rnea.h"
#include "wbc/dynamics/wheel_contact.h"
#include "wbc/errors.h"
#include "wbc/qp/qp_file.h"

namespace wbc {
namespace {

ConstraintSettings MakeConstraintSettings(const Model& model, const ControllerSetup& setup) {
  ConstraintSettings s;
  s.horizon_s = setup.control_period_s;
  s.friction_mu = setup.config.friction_mu;
  s.friction_margin = setup.config.friction_margin;
  s.normal_force_min_n = setup.config.normal_force_min_n;
  s.normal_force_max_n = setup.config.normal_force_max_n;
  s.q_lower = model.JointLowerLimits();
  s.q_upper = model.JointUpperLimits();
  s.qd_max = model.JointVelocityLimits();
  s.tau_max = model.JointEffortLimits();
  return s;
}

}  // namespace

const char* ToString(ControllerStatus status) {
  switch (status) {
    case ControllerStatus::kOk:
      return "ok";
    case ControllerStatus::kInvalidInput:
      return "invalid_input";
    case ControllerStatus::kDynamicsError:
      return "dynamics_error";
    case ControllerStatus::kQpFailed:
      return "qp_failed";
  }
  return "unknown";
}

Controller::Controller(const Model& model, const ControllerSetup& setup)
    : model_(model),
      setup_(setup),
      nv_(model.nv()),
      na_(model.num_joints()),
      ws_(model),
      quadruped_(model),
      slip_(setup.config.slip),
      Jc_wheel_(3, model.nv()),
      contacts_(model.nv()),
      maps_(model.nv()),
      joint_cost_(model.nv()),
      constraints_(MakeConstraintSettings(model, setup), kNumWheels) {
  if (nv_ > kMaxDof || na_ > kMaxActuated) {
    throw ConfigError(model.source() + ": the model has " + std::to_string(nv_) +
                      " DOF; the controller is built for at most " + std::to_string(kMaxDof));
  }
  TaskRobotInfo robot;
  for (int k = 0; k < kNumWheels; ++k) {
    const std::string& joint = setup.wheel_joints[static_cast<std::size_t>(k)];
    const int body = model.FindJoint(joint);
    if (body < 0) throw ConfigError(model.source() + ": no wheel joint '" + joint + "'");
    wheel_bodies_[static_cast<std::size_t>(k)] = body;
    robot.wheel_bodies[static_cast<std::size_t>(k)] = body;
  }
  robot.end_effector_frame = model.FindFrame(setup.end_effector_frame);
  if (robot.end_effector_frame >= 0) {
    hand_force_ =
        std::make_unique<HandForce>(model, robot.end_effector_frame, setup.config.hand_force,
                                    setup.config.hand_load, setup.control_period_s);
  }
  if (setup.config.tasks.empty()) throw ConfigError("controller: the task stack is empty");
  if (static_cast<int>(setup.config.tasks.size()) > NullspaceTaskMaps::kMaxTasks) {
    throw ConfigError("controller: at most " + std::to_string(NullspaceTaskMaps::kMaxTasks) +
                      " tasks are supported");
  }
  task_rows_.push_back(0);
  for (const TaskConfig& config : setup.config.tasks) {
    tasks_.push_back(MakeTask(model, robot, config));
    task_rows_.push_back(task_rows_.back() + tasks_.back()->dim());
    task_scalar_weight_.push_back(config.weight.mean());
  }
  const int rows = task_rows_.back();
  if (rows > kMaxStackDim) {
    throw ConfigError("controller: the tasks have " + std::to_string(rows) + " rows; at most " +
                      std::to_string(kMaxStackDim) + " are supported");
  }
  J_.setZero(rows, nv_);
  Jd_qd_.setZero(rows);
  xdd_ref_.setZero(rows);
  w_diag_.resize(rows);
  for (std::size_t i = 0; i < tasks_.size(); ++i) {
    w_diag_.segment(task_rows_[i], tasks_[i]->dim()) = tasks_[i]->weight();
  }
  A_T_.setZero(rows, na_);
  B_.setZero(rows);
  M_inv_.setZero(nv_, nv_);
  L_inv_.setZero(nv_, nv_);
  h_.setZero(nv_);
  H_.setZero(na_, na_);
  g_.setZero(na_);
  tau_max_ = model.JointEffortLimits();

  qp_dims_ = constraints_.dims();
  problem_ = qp::QpProblem(qp_dims_);
  qp::ActiveSetSettings qp_settings;
  qp_settings.max_iterations = setup.config.qp_max_iterations;
  qp_settings.max_time_s = setup.clock != nullptr ? setup.config.qp_time_budget_s
                                                  : std::numeric_limits<double>::infinity();
  qp_settings.clock = setup.clock;
  solver_ = std::make_unique<qp::ActiveSetSolver>(qp_dims_, qp_settings);
  if (setup.config.formulation == Formulation::kHierarchical) {
    hierarchy_ =
        std::make_unique<HierarchicalQp>(qp_dims_, static_cast<int>(tasks_.size()), qp_settings);
    hierarchy_->set_reference_form(setup.reference_tick);
  }
  result_ = qp::QpResult(qp_dims_);
  warm_ = qp::ActiveSet(qp_dims_);
  last_good_tau_ = Eigen::VectorXd::Zero(na_);
  damping_tau_ = Eigen::VectorXd::Zero(na_);
  scale_ = Eigen::VectorXd::Ones(na_);
  reference_ = MakeReference();
  const bool nullspace = setup.config.formulation == Formulation::kNullspaceOpspace ||
                         setup.config.formulation == Formulation::kNullspaceJointspace;
  contacts_.set_compute_phi(nullspace && setup.config.contact_consistent_nullspace);
  maps_.set_metric(setup.config.contact_consistent_nullspace ? NullspaceMetric::kContactConsistent
                                                             : NullspaceMetric::kInverseInertia);
  maps_.set_truncation(setup.config.truncation);
  maps_.set_always_recursive(setup.reference_tick);
  contacts_.set_printed_form(setup.reference_tick);
  // Only the printed recursion reads the generalized-force maps (16a, 16b).
  contacts_.set_compute_generalized_force(
      nullspace && (setup.reference_tick || !setup.config.contact_consistent_nullspace));
  maps_.set_compute_projected_forces(setup.config.formulation == Formulation::kNullspaceJointspace);
}

Controller::~Controller() = default;

void Controller::Reset() noexcept {
  have_warm_ = false;
  if (hierarchy_) hierarchy_->Reset();
  last_good_tau_.setZero();
  consecutive_failures_ = 0;
  terrain_.Reset();
  if (hand_force_) hand_force_->Reset();
  slip_.Reset();
  for (int k = 0; k < kNumWheels; ++k) constraints_.SetFrictionScale(k, 1.0);
}

ControllerState Controller::MakeState() const {
  ControllerState s;
  s.q = model_.NeutralConfiguration();
  s.v = Eigen::VectorXd::Zero(nv_);
  return s;
}

ControllerReference Controller::MakeReference() const {
  ControllerReference r;
  r.posture = Eigen::VectorXd::Zero(na_);
  return r;
}

ControllerOutput Controller::MakeOutput() const {
  ControllerOutput o;
  o.tau = Eigen::VectorXd::Zero(na_);
  o.tau_qp = Eigen::VectorXd::Zero(na_);
  o.contact_force = Eigen::VectorXd::Zero(3 * kNumWheels);
  o.task_error = Eigen::VectorXd::Zero(task_rows_.back());
  return o;
}

double Controller::Now() const noexcept { return setup_.clock != nullptr ? setup_.clock() : 0.0; }

void Controller::DampingTorque(const ControllerState& state,
                               Eigen::Ref<Eigen::VectorXd> tau) const noexcept {
  for (int j = 0; j < na_; ++j) {
    const double qd = (state.v.size() == nv_) ? state.v(6 + j) : 0.0;
    const double t = std::isfinite(qd) ? -setup_.damping_nms * qd : 0.0;
    tau(j) = std::clamp(t, -tau_max_(j), tau_max_(j));
  }
}

bool Controller::ValidInput(const ControllerState& state,
                            const ControllerReference& reference) const noexcept {
  if (state.q.size() != model_.nq() || state.v.size() != nv_) return false;
  if (!state.q.allFinite() || !state.v.allFinite()) return false;
  if (std::abs(state.q.segment<4>(3).norm() - 1.0) > 0.1) return false;
  if (state.v.cwiseAbs().maxCoeff() > setup_.max_speed) return false;
  if (!state.ground_normal_W.allFinite() || std::abs(state.ground_normal_W.norm() - 1.0) > 0.1) {
    return false;
  }
  // A joint far beyond its limit is a sensor fault, not a state to control from.
  constexpr double kLimitMargin = 0.5;  // [rad]
  for (int i = 1; i < model_.num_bodies(); ++i) {
    const Body& b = model_.body(i);
    const double q = state.q(b.q_index);
    if (q < b.limits.lower - kLimitMargin || q > b.limits.upper + kLimitMargin) return false;
  }
  const ControllerReference& r = reference;
  const bool finite = r.p_WG.allFinite() && r.v_WG.allFinite() && r.a_WG.allFinite() &&
                      r.w_G.allFinite() && r.R_WB.coeffs().allFinite() && r.w_WB_W.allFinite() &&
                      r.q_wheel.allFinite() && r.qd_wheel.allFinite() && r.qdd_wheel.allFinite() &&
                      r.p_WE.allFinite() && r.v_WE.allFinite() && r.a_WE.allFinite() &&
                      r.R_WE.coeffs().allFinite() && r.w_WE.allFinite() && r.dw_WE.allFinite() &&
                      r.suspension_x_B.allFinite() && r.posture.size() == na_ &&
                      r.posture.allFinite();
  if (!finite) return false;
  if (std::abs(r.R_WB.norm() - 1.0) > 0.1 || std::abs(r.R_WE.norm() - 1.0) > 0.1) return false;
  return ValidHandForce(state, reference);
}

// The hand's force row (docs/controller.md, "Force-regulated hand contact"): a finite measurement
// when there is one; a unit axis and a force in [0, max_force_n] when the row is on.
bool Controller::ValidHandForce(const ControllerState& state,
                                const ControllerReference& r) const noexcept {
  if (state.hand_force_measured && !state.hand_force_W.allFinite()) return false;
  switch (r.hand_force_mode) {
    case HandForceMode::kNone:
      return true;
    case HandForceMode::kRegulate:
    case HandForceMode::kLimit:
      break;
    default:
      return false;
  }
  if (!hand_force_) return false;
  if (!r.hand_force_axis_W.allFinite() || std::abs(r.hand_force_axis_W.norm() - 1.0) > 0.1) {
    return false;
  }
  return std::isfinite(r.hand_force_n) && r.hand_force_n >= 0.0 &&
         r.hand_force_n <= setup_.config.hand_force.max_force_n;
}

bool Controller::ComputeDynamics(const ControllerState& state) noexcept {
  ForwardKinematics(model_, state.q, state.v, &ws_);
  CrbaAtPlacements(model_, &ws_);
  if (setup_.reference_tick) {
    if (!FactorizeMassMatrix(&ws_)) return false;
    M_inv_.setIdentity(nv_, nv_);
    ws_.M_llt.solveInPlace(M_inv_);
  } else {
    // The branch-induced sparsity of M (docs/dynamics.md, "The sparse factorization of M").
    if (!FactorizeMassMatrixLtl(&ws_)) return false;
    MassMatrixInverseLtl(ws_, L_inv_, M_inv_);
  }
  h_ = NonlinearEffectsAtKinematics(model_, &ws_);
  ComputeCentroidal(model_, ws_, BodySubset::kQuadruped, &quadruped_);
  return M_inv_.allFinite() && h_.allFinite();
}

void Controller::ComputeContacts(const ControllerState& state) noexcept {
  int count = 0;
  for (int k = 0; k < kNumWheels; ++k) {
    in_contact_[static_cast<std::size_t>(k)] = state.wheel_in_contact[static_cast<std::size_t>(k)];
    if (in_contact_[static_cast<std::size_t>(k)]) ++count;
  }
  Jc_.resize(3 * count, nv_);
  Jcd_qd_.resize(3 * count);
  terrain_.Update(model_, ws_, wheel_bodies_, in_contact_, state.ground_normal_W,
                  setup_.wheel_radius_m, setup_.control_period_s);
  int row = 0;
  for (int k = 0; k < kNumWheels; ++k) {
    const int body = wheel_bodies_[static_cast<std::size_t>(k)];
    // Contact frame (t, b, u): u the estimated normal of the terrain under this wheel, t the
    // rolling direction (spin axis x n), b = u x t; it does not spin with the wheel.
    const Eigen::Vector3d& n = terrain_.normal(k);
    const Eigen::Vector3d axis =
        ws_.X_WB[static_cast<std::size_t>(body)].rotation() * model_.body(body).axis_B;
    Eigen::Vector3d t = axis.cross(n);
    t = t.norm() > 1e-6 ? t.normalized() : Eigen::Vector3d::UnitX();
    Eigen::Matrix3d& R = R_WC_[static_cast<std::size_t>(k)];
    R.col(0) = t;
    R.col(1) = n.cross(t);
    R.col(2) = n;
    if (!in_contact_[static_cast<std::size_t>(k)]) continue;
    WheelContactJacobian(model_, ws_, body, setup_.wheel_radius_m, Jc_wheel_, n);
    Jc_.middleRows(row, 3) = Jc_wheel_;
    Jcd_qd_.segment(row, 3) = WheelContactJdotV(model_, ws_, body, setup_.wheel_radius_m, n);
    row += 3;
  }
  // Slip: a slipping wheel's pyramid tightened from this tick's QP on (docs/controller.md,
  // "Margins").
  std::array<Eigen::Vector3d, kNumWheels> normals;
  for (int k = 0; k < kNumWheels; ++k) normals[static_cast<std::size_t>(k)] = terrain_.normal(k);
  slip_.Update(model_, ws_, wheel_bodies_, in_contact_, normals, setup_.wheel_radius_m);
  for (int k = 0; k < kNumWheels; ++k) constraints_.SetFrictionScale(k, slip_.friction_scale(k));
}

void Controller::ComputeTasks(const ControllerState& state,
                              const ControllerReference& reference) noexcept {
  // The hand's force row first: the end-effector task reads it (tasks.h, TaskContext).
  if (hand_force_) hand_force_->Update(model_, ws_, state, reference);
  const TaskContext ctx{model_, ws_, quadruped_, state, reference, hand_force_.get()};
  for (std::size_t i = 0; i < tasks_.size(); ++i) {
    const int row = task_rows_[i];
    const int m = tasks_[i]->dim();
    tasks_[i]->Compute(ctx, J_.middleRows(row, m), Jd_qd_.segment(row, m),
                       xdd_ref_.segment(row, m));
  }
}

bool Controller::ComputeMapsAndCost() noexcept {
  const ControllerConfig& c = setup_.config;
  const int K = static_cast<int>(tasks_.size());
  if (c.formulation == Formulation::kWeighted || c.formulation == Formulation::kHierarchical) {
    // The baseline and the strict hierarchy: every task's exact acceleration map, no
    // projections. The hierarchy takes its Jacobi scale from the weighted cost below.
    // (Joint-space tasks' rows are gathers: StackProducts.)
    if (!stack_.Analyze(J_, task_rows_.data(), K)) return false;
    stack_.Left(J_, contacts_.Aq_T(), &A_T_);
    stack_.Left(J_, contacts_.Bq(), &B_);
    B_ += Jd_qd_;
  } else {
    const double threshold =
        c.truncation == TruncationRule::kTaskInertia ? c.task_inertia_threshold : c.eigen_threshold;
    if (!maps_.Compute(M_inv_, h_, contacts_, J_, Jd_qd_, task_rows_.data(), K, threshold)) {
      return false;
    }
    A_T_ = maps_.A_T();
    B_ = maps_.B();
  }
  if (c.formulation == Formulation::kNullspaceJointspace) {
    return joint_cost_.Compute(contacts_, maps_, xdd_ref_, task_rows_.data(), K,
                               task_scalar_weight_.data(), c.regularization, &H_, &g_);
  }
  // Algorithm 1's trailing rank-0 tasks have zero maps: the cost leaves their rows out.
  int rows = task_rows_.back();
  if (c.formulation == Formulation::kNullspaceOpspace) {
    for (int i = K - 1; i >= 0 && maps_.rank(i) == 0; --i) rows = task_rows_[i];
  }
  OperationalSpaceCost(A_T_, B_, xdd_ref_, w_diag_, c.regularization, &H_, &g_, rows);
  return H_.allFinite() && g_.allFinite();
}

void Controller::ScaleProblem() noexcept {
  // The solver sees tau = D tau_s with D = diag(H)^-1/2: unit diagonal, so that its relative
  // pivot tolerance and the regularization act alike on wheel and leg torques.
  for (int i = 0; i < na_; ++i) {
    const double d = H_(i, i);
    scale_(i) = d > 0.0 ? 1.0 / std::sqrt(d) : 1.0;
  }
  for (int j = 0; j < na_; ++j) {
    for (int i = 0; i < na_; ++i) problem_.H(i, j) = H_(i, j) * scale_(i) * scale_(j);
  }
  problem_.g = g_.cwiseProduct(scale_);
  problem_.A = problem_.A * scale_.asDiagonal();
  problem_.lb = problem_.lb.cwiseQuotient(scale_);
  problem_.ub = problem_.ub.cwiseQuotient(scale_);
}

qp::QpProblem Controller::LastProblemInTorques() const {
  // Undo ScaleProblem: tau_s = tau / scale.
  qp::QpProblem p = problem_;
  const Eigen::VectorXd inv = scale_.cwiseInverse();
  p.H = inv.asDiagonal() * problem_.H * inv.asDiagonal();
  p.g = problem_.g.cwiseProduct(inv);
  p.A = problem_.A * inv.asDiagonal();
  p.lb = problem_.lb.cwiseProduct(scale_);
  p.ub = problem_.ub.cwiseProduct(scale_);
  return p;
}

void Controller::WriteLastQp(const std::string& path) const {
  std::ostringstream text;
  text << "# wbc::Controller tick: the QP as the solver saw it. Its variables are Jacobi-scaled\n"
       << "# torques: tau_qp[i] = scale[i] * x[i] [N m] (docs/controller.md, step 9).\n"
       << "# scale:" << std::setprecision(17);
  for (Eigen::Index i = 0; i < scale_.size(); ++i) text << " " << scale_(i);
  text << "\n" << qp::FormatQpText(problem_);
  std::ofstream out(path);
  out << text.str();
  out.close();
  if (!out) throw ConfigError(path + ": cannot write the QP instance file");
}

void Controller::Fallback(const ControllerState& state, ControllerStatus status,
                          ControllerOutput* out) noexcept {
  DampingTorque(state, damping_tau_);
  if (status == ControllerStatus::kInvalidInput) {
    out->tau = damping_tau_;
  } else {
    out->tau = last_good_tau_ + setup_.fallback_decay * (damping_tau_ - last_good_tau_);
  }
  last_good_tau_ = out->tau;
  out->tau_qp.setZero();
  out->contact_force.setZero();
  out->task_error.setZero();
  out->status = status;
  out->consecutive_failures = ++consecutive_failures_;
  have_warm_ = false;
  if (hierarchy_) hierarchy_->Reset();
}

ControllerStatus Controller::Update(const ControllerState& state,
                                    const ControllerReference& reference,
                                    ControllerOutput* out) noexcept {
  if (out == nullptr) return ControllerStatus::kInvalidInput;
  const double t0 = Now();
  out->times = StageTimes{};
  out->qp_status = qp::QpStatus::kInvalidInput;
  out->qp_iterations = 0;
  out->qp_active_constraints = 0;
  if (!ValidInput(state, reference)) {
    Fallback(state, ControllerStatus::kInvalidInput, out);
    return out->status;
  }
  if (!ComputeDynamics(state)) {
    Fallback(state, ControllerStatus::kDynamicsError, out);
    return out->status;
  }
  ComputeContacts(state);
  // The wheel task rolls the terrain's arc length, not its horizontal projection.
  reference_ = reference;
  reference_.q_wheel += terrain_.angle_offset();
  reference_.qd_wheel += terrain_.rate_offset();
  ComputeTasks(state, reference_);
  // The hand's contact force and its estimated load as known generalized forces (eq. 28).
  if (hand_force_) h_ -= hand_force_->generalized_force();
  const double t1 = Now();
  out->times.dynamics = t1 - t0;
  if (!contacts_.Compute(M_inv_, h_, Jc_, Jcd_qd_)) {
    Fallback(state, ControllerStatus::kDynamicsError, out);
    return out->status;
  }
  const bool cost_ok = ComputeMapsAndCost();
  const double t2 = Now();
  out->times.projections = t2 - t1;
  if (!cost_ok) {
    Fallback(state, ControllerStatus::kDynamicsError, out);
    return out->status;
  }
  constraints_.Fill(state.q.tail(na_), state.v.tail(na_), contacts_, in_contact_, R_WC_, &problem_);
  ScaleProblem();
  const double t3 = Now();
  out->times.cost = t3 - t2;
  qp::QpStatus qp_status = qp::QpStatus::kOptimal;
  if (hierarchy_) {
    qp_status = hierarchy_->Solve(problem_, A_T_, B_, xdd_ref_, w_diag_, scale_, task_rows_.data(),
                                  static_cast<int>(tasks_.size()), setup_.config.regularization);
    result_.x = hierarchy_->x();
    result_.input_error = qp::QpInputError::kNone;
    out->qp_iterations = hierarchy_->iterations();
    out->qp_active_constraints = hierarchy_->active_constraints();
  } else {
    qp_status = have_warm_ ? solver_->SolveWarm(problem_, warm_, &result_)
                           : solver_->Solve(problem_, &result_);
    out->qp_iterations = result_.iterations;
    out->qp_active_constraints = result_.active.size();
  }
  const double t4 = Now();
  out->times.qp = t4 - t3;
  out->qp_status = qp_status;
  out->qp_input_error = result_.input_error;
  if (qp_status != qp::QpStatus::kOptimal || !result_.x.allFinite()) {
    Fallback(state, ControllerStatus::kQpFailed, out);
    out->qp_status = qp_status;
    out->times.total = Now() - t0;
    return out->status;
  }
  if (!hierarchy_) {
    warm_.rows = result_.active.rows;
    warm_.bounds = result_.active.bounds;
    have_warm_ = true;
  }
  out->tau_qp = result_.x.cwiseProduct(scale_);
  // The QP's bounds are the limits, so this clamp moves a torque by the solver's tolerance at
  // most; it keeps the written torque strictly inside them.
  out->tau = out->tau_qp.cwiseMax(-tau_max_).cwiseMin(tau_max_);
  last_good_tau_ = out->tau;
  consecutive_failures_ = 0;
  out->consecutive_failures = 0;
  // Predicted contact forces (9) and the true task acceleration errors of this torque.
  out->contact_force.setZero();
  int active = 0;
  for (int k = 0; k < kNumWheels; ++k) {
    if (!in_contact_[static_cast<std::size_t>(k)]) continue;
    out->contact_force.segment<3>(3 * k).noalias() =
        contacts_.Ac_T().middleRows(3 * active, 3) * out->tau_qp;
    out->contact_force.segment<3>(3 * k) += contacts_.Bc().segment(3 * active, 3);
    ++active;
  }
  NullspaceTaskMaps::VectorN qdd(nv_);
  qdd.noalias() = contacts_.Aq_T() * out->tau_qp;
  qdd += contacts_.Bq();
  out->task_error = xdd_ref_ - Jd_qd_;
  out->task_error.noalias() -= J_ * qdd;
  out->status = ControllerStatus::kOk;
  out->times.total = Now() - t0;
  return out->status;
}

}  // namespace wbc
