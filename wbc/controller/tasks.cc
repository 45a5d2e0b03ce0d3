#include "wbc/controller/tasks.h"

#include <algorithm>

#include "wbc/dynamics/jacobians.h"
#include "wbc/errors.h"
#include "wbc/spatial/spatial_inertia.h"

namespace wbc {

Task::Task(const TaskConfig& config, int dim) : config_(config), dim_(dim) {
  if (config.weight.size() != dim || config.kp.size() != dim || config.kd.size() != dim) {
    throw ConfigError("task '" + config.name + "': weight, kp and kd must have " +
                      std::to_string(dim) + " entries");
  }
  error_ = Eigen::VectorXd::Zero(dim);
}

void Task::Impedance(const Eigen::Ref<const Eigen::VectorXd>& feedforward,
                     const Eigen::Ref<const Eigen::VectorXd>& e,
                     const Eigen::Ref<const Eigen::VectorXd>& ed,
                     Eigen::Ref<Eigen::VectorXd> xdd_ref) const noexcept {
  xdd_ref = feedforward + config_.kp.cwiseProduct(e) + config_.kd.cwiseProduct(ed);
}

Eigen::Vector3d RotationError(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) noexcept {
  const Eigen::AngleAxisd aa(R_a * R_b.transpose());
  return aa.angle() * aa.axis();
}

namespace {

// Eq. (26): the quadruped CoM position (world) below three angular rows, whose quantity
// ComAngular chooses (docs/controller.md, "The CoM task's angular rows"). Either way the P and
// the D term act on one quantity and its own rate:
//   kBaseOrientation  rows w_B (base axes, v's first three): J = [I 0], Jd qd = 0 (vd's first
//                     three are d/dt w_B), e = R_WB' log(R^d R_WB'), ed = w^d - w_B
//   kMomentum         rows inv(I_G) kG (G = base axes), D only: ed = w^d - inv(I_G) kG
// The paper's task is kMomentum. It leaves the trunk's attitude to nothing once the legs move:
// the legs can keep the average angular velocity at zero while the trunk pitches (the P term
// this task used to add on the base orientation, with a D term on the average angular velocity,
// was satisfied by a trunk turning at 0.3 rad/s against folding hind legs).
class ComTask final : public Task {
 public:
  explicit ComTask(const TaskConfig& config) : Task(config, 6) {
    if (config.com_angular == ComAngular::kMomentum && !config.kp.head<3>().isZero()) {
      throw ConfigError("task '" + config.name +
                        "': angular: momentum has no orientation to pull; kp's first three "
                        "entries must be 0");
    }
  }

  void Compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J,
               Eigen::Ref<Eigen::VectorXd> Jd_qd,
               Eigen::Ref<Eigen::VectorXd> xdd_ref) noexcept override {
    const Centroidal& G = ctx.quadruped;
    const ControllerReference& r = ctx.reference;
    Eigen::Matrix<double, 6, 1> ff, ed;
    if (config_.com_angular == ComAngular::kBaseOrientation) {
      J.topRows<3>().setZero();
      J.topLeftCorner<3, 3>().setIdentity();
      Jd_qd.head<3>().setZero();
      const Eigen::Matrix3d& R_WB = ctx.ws.X_WB[0].rotation();
      error_.head<3>() = R_WB.transpose() * RotationError(r.R_WB.toRotationMatrix(), R_WB);
      ed.head<3>() = r.w_G - ctx.state.v.head<3>();
    } else {
      J.topRows<3>() = G.J_G.topRows<3>();
      Jd_qd.head<3>() = G.JGdot_v.head<3>();
      error_.head<3>().setZero();
      ed.head<3>() = r.w_G - G.J_G.topRows<3>() * ctx.state.v;
    }
    J.bottomRows<3>() = G.J_com_W;
    Jd_qd.tail<3>() = G.a_WG_bias;
    error_.tail<3>() = r.p_WG - G.p_WG;
    ff << Eigen::Vector3d::Zero(), r.a_WG;
    ed.tail<3>() = r.v_WG - G.v_WG;
    Impedance(ff, error_, ed, xdd_ref);
  }
};

// Eq. (27) in joint space: the wheel joints' accelerations, the P term's angle error bounded
// (kWheelMaxAngleErrorRad, tasks.h).
class WheelTask final : public Task {
 public:
  WheelTask(const Model& model, const TaskRobotInfo& robot, const TaskConfig& config)
      : Task(config, kNumWheels) {
    for (int k = 0; k < kNumWheels; ++k) {
      const Body& wheel = model.body(robot.wheel_bodies[static_cast<std::size_t>(k)]);
      v_index_[static_cast<std::size_t>(k)] = wheel.v_index;
      q_index_[static_cast<std::size_t>(k)] = wheel.q_index;
    }
  }

  void Compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J,
               Eigen::Ref<Eigen::VectorXd> Jd_qd,
               Eigen::Ref<Eigen::VectorXd> xdd_ref) noexcept override {
    J.setZero();
    Jd_qd.setZero();
    Eigen::Vector4d e, ed;
    for (int k = 0; k < kNumWheels; ++k) {
      const int v = v_index_[static_cast<std::size_t>(k)];
      J(k, v) = 1.0;
      error_(k) = ctx.reference.q_wheel(k) - ctx.state.q(q_index_[static_cast<std::size_t>(k)]);
      e(k) = std::clamp(error_(k), -kWheelMaxAngleErrorRad, kWheelMaxAngleErrorRad);
      ed(k) = ctx.reference.qd_wheel(k) - ctx.state.v(v);
    }
    Impedance(ctx.reference.qdd_wheel, e, ed, xdd_ref);
  }

 private:
  std::array<int, kNumWheels> v_index_{};
  std::array<int, kNumWheels> q_index_{};
};

// Eq. (29) as a Cartesian impedance of the end-effector frame, mixed (world-axes) velocity.
class EndEffectorTask final : public Task {
 public:
  EndEffectorTask(const Model& model, const TaskRobotInfo& robot, const TaskConfig& config)
      : Task(config, 6), frame_(robot.end_effector_frame), J6_(6, model.nv()) {
    const Frame& f = model.frames().at(static_cast<std::size_t>(frame_));
    body_ = f.body;
    X_BF_ = f.X_BF;
  }

  void Compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J,
               Eigen::Ref<Eigen::VectorXd> Jd_qd,
               Eigen::Ref<Eigen::VectorXd> xdd_ref) noexcept override {
    FrameJacobian(ctx.model, ctx.ws, body_, X_BF_, JacobianFrame::kMixed, J6_);
    J = J6_;
    Jd_qd = FrameJdotV(ctx.model, ctx.ws, body_, X_BF_, JacobianFrame::kMixed);
    const RigidTransform X_WF = ctx.ws.X_WB[static_cast<std::size_t>(body_)] * X_BF_;
    const Eigen::Matrix<double, 6, 1> V = J6_ * ctx.state.v;
    const ControllerReference& r = ctx.reference;
    error_.head<3>() = RotationError(r.R_WE.toRotationMatrix(), X_WF.rotation());
    error_.tail<3>() = r.p_WE - X_WF.translation();
    Eigen::Matrix<double, 6, 1> ff, ed;
    ff << r.dw_WE, r.a_WE;
    ed << r.w_WE - V.head<3>(), r.v_WE - V.tail<3>();
    Impedance(ff, error_, ed, xdd_ref);
    if (ctx.hand_force != nullptr && ctx.hand_force->active()) {
      const Eigen::Vector3d a_pd = xdd_ref.tail<3>();
      xdd_ref.tail<3>() = ctx.hand_force->ShapeLinearDemand(a_pd);
    }
  }

 private:
  int frame_;
  int body_ = 0;
  RigidTransform X_BF_;
  Matrix6Xd J6_;
};

// Eq. (30): base orientation (use the weights to keep pitch only, as in the paper).
class BaseOrientationTask final : public Task {
 public:
  BaseOrientationTask(const Model& model, const TaskConfig& config)
      : Task(config, 3), J6_(6, model.nv()) {}

  void Compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J,
               Eigen::Ref<Eigen::VectorXd> Jd_qd,
               Eigen::Ref<Eigen::VectorXd> xdd_ref) noexcept override {
    FrameJacobian(ctx.model, ctx.ws, 0, RigidTransform::Identity(), JacobianFrame::kMixed, J6_);
    J = J6_.topRows<3>();
    Jd_qd = FrameJdotV(ctx.model, ctx.ws, 0, RigidTransform::Identity(), JacobianFrame::kMixed)
                .head<3>();
    const Eigen::Matrix3d& R_WB = ctx.ws.X_WB[0].rotation();
    error_ = RotationError(ctx.reference.R_WB.toRotationMatrix(), R_WB);
    const Eigen::Vector3d w = J6_.topRows<3>() * ctx.state.v;
    const Eigen::Vector3d ff = Eigen::Vector3d::Zero();
    const Eigen::Vector3d ed = ctx.reference.w_WB_W - w;
    Impedance(ff, error_, ed, xdd_ref);
  }

 private:
  Matrix6Xd J6_;
};

// Eq. (31): the legs' suspension, p_g = the x positions of the wheel centres relative to the
// base, in base axes. p_rel = R_WB' (p_WC - p_WB) depends on the leg joints only; its rate and
// its rate's derivative at vd = 0 follow from the world point Jacobians of the wheel centre C
// and the base origin Bo, with w_B the base angular velocity in base axes (v's first three):
//   pd_rel  = R' (J_C - J_Bo) v + p_rel x w_B
//   Jd v    = R' (a_C - a_Bo) - w_B x R' (v_C - v_Bo) + pd_rel x w_B      (a_*: bias accelerations)
class SuspensionTask final : public Task {
 public:
  SuspensionTask(const Model& model, const TaskRobotInfo& robot, const TaskConfig& config)
      : Task(config, kNumWheels),
        wheels_(robot.wheel_bodies),
        J_C_(3, model.nv()),
        J_Bo_(3, model.nv()),
        J_rel_(3, model.nv()) {}

  void Compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J,
               Eigen::Ref<Eigen::VectorXd> Jd_qd,
               Eigen::Ref<Eigen::VectorXd> xdd_ref) noexcept override {
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    const Eigen::Matrix3d& R = ctx.ws.X_WB[0].rotation();
    const Eigen::Vector3d& p_WB = ctx.ws.X_WB[0].translation();
    const Eigen::Vector3d w_B = ctx.state.v.head<3>();
    PointJacobian(ctx.model, ctx.ws, 0, zero, J_Bo_);
    const Eigen::Vector3d v_Bo = J_Bo_ * ctx.state.v;
    const Eigen::Vector3d a_Bo = PointJdotV(ctx.model, ctx.ws, 0, zero);
    Eigen::Vector4d ed;
    for (int k = 0; k < kNumWheels; ++k) {
      const int body = wheels_[static_cast<std::size_t>(k)];
      PointJacobian(ctx.model, ctx.ws, body, zero, J_C_);
      const Eigen::Vector3d p_rel =
          R.transpose() * (ctx.ws.X_WB[static_cast<std::size_t>(body)].translation() - p_WB);
      J_rel_ = R.transpose() * (J_C_ - J_Bo_);
      J_rel_.leftCols<3>() += Skew(p_rel);
      const Eigen::Vector3d v_C = J_C_ * ctx.state.v;
      const Eigen::Vector3d pd_rel = J_rel_ * ctx.state.v;
      const Eigen::Vector3d a_C = PointJdotV(ctx.model, ctx.ws, body, zero);
      const Eigen::Vector3d jd = R.transpose() * (a_C - a_Bo) -
                                 w_B.cross(R.transpose() * (v_C - v_Bo)) + pd_rel.cross(w_B);
      J.row(k) = J_rel_.row(0);
      Jd_qd(k) = jd.x();
      error_(k) = ctx.reference.suspension_x_B(k) - p_rel.x();
      ed(k) = -pd_rel.x();
    }
    const Eigen::Vector4d ff = Eigen::Vector4d::Zero();
    Impedance(ff, error_, ed, xdd_ref);
  }

 private:
  std::array<int, kNumWheels> wheels_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_C_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_Bo_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_rel_;
};

// Joint posture, the lowest priority: keeps the redundancy of the arm and legs well defined.
// Continuous joints (the wheels) are left out: their angle is no posture, the wheel task owns
// them, and four fewer rows make eq. (20)'s eigen-decomposition of this task about 40 % cheaper.
class PostureTask final : public Task {
 public:
  PostureTask(const Model& model, const TaskConfig& config)
      : Task(Restricted(model, config), static_cast<int>(LimitedJoints(model).size())),
        joints_(LimitedJoints(model)),
        e_(dim_),
        ed_(dim_),
        zero_(Eigen::VectorXd::Zero(dim_)) {}

  void Compute(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J,
               Eigen::Ref<Eigen::VectorXd> Jd_qd,
               Eigen::Ref<Eigen::VectorXd> xdd_ref) noexcept override {
    J.setZero();
    Jd_qd.setZero();
    for (int r = 0; r < dim_; ++r) {
      const int j = joints_[static_cast<std::size_t>(r)];  // joint index, velocity 6 + j
      J(r, 6 + j) = 1.0;
      error_(r) = ctx.reference.posture(j) - ctx.state.q(kBaseNq + j);
      ed_(r) = -ctx.state.v(6 + j);
    }
    Impedance(zero_, error_, ed_, xdd_ref);
  }

  static std::vector<int> LimitedJoints(const Model& model) {
    std::vector<int> joints;
    for (int i = 1; i < model.num_bodies(); ++i) {
      if (model.body(i).joint_type != JointType::kContinuous) joints.push_back(i - 1);
    }
    return joints;
  }

 private:
  // The configuration gives one entry per joint; keep those of the posture's joints.
  static TaskConfig Restricted(const Model& model, const TaskConfig& config) {
    const std::vector<int> joints = LimitedJoints(model);
    if (config.weight.size() != model.num_joints() || config.kp.size() != model.num_joints() ||
        config.kd.size() != model.num_joints()) {
      throw ConfigError("task '" + config.name + "': weight, kp and kd must have one entry per " +
                        "joint (" + std::to_string(model.num_joints()) + ")");
    }
    TaskConfig out = config;
    const auto n = static_cast<Eigen::Index>(joints.size());
    out.weight.resize(n);
    out.kp.resize(n);
    out.kd.resize(n);
    for (Eigen::Index r = 0; r < n; ++r) {
      const int j = joints[static_cast<std::size_t>(r)];
      out.weight(r) = config.weight(j);
      out.kp(r) = config.kp(j);
      out.kd(r) = config.kd(j);
    }
    return out;
  }

  std::vector<int> joints_;
  Eigen::VectorXd e_;
  Eigen::VectorXd ed_;
  Eigen::VectorXd zero_;
};

}  // namespace

std::unique_ptr<Task> MakeTask(const Model& model, const TaskRobotInfo& robot,
                               const TaskConfig& config) {
  if (config.type == "com") return std::make_unique<ComTask>(config);
  if (config.type == "wheels") return std::make_unique<WheelTask>(model, robot, config);
  if (config.type == "end_effector") {
    if (robot.end_effector_frame < 0) {
      throw ConfigError("task '" + config.name + "': the model has no end-effector frame");
    }
    return std::make_unique<EndEffectorTask>(model, robot, config);
  }
  if (config.type == "base_orientation") {
    return std::make_unique<BaseOrientationTask>(model, config);
  }
  if (config.type == "posture") return std::make_unique<PostureTask>(model, config);
  if (config.type == "suspension") return std::make_unique<SuspensionTask>(model, robot, config);
  throw ConfigError("task '" + config.name + "': type '" + config.type +
                    "' is not implemented by this build (supported: com, wheels, end_effector, "
                    "base_orientation, suspension, posture)");
}

}  // namespace wbc
