// Every task's Jd qd against the central difference of J(q(t)) v along q(t) = q (+) v t, and its
// J against the rate of its position-level quantity, on random TowrISIR states.

#include "wbc/controller/tasks.h"

#include <gtest/gtest.h>

#include <random>

#include "daemon/config/config.h"
#include "wbc/dynamics/configuration.h"
#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/wheel_contact.h"
#include "wbc/errors.h"

namespace {

struct Evaluation {
  Eigen::MatrixXd J;
  Eigen::VectorXd Jd_qd;
  Eigen::VectorXd error;
};

class TaskFixture {
 public:
  TaskFixture()
      : robot_(wbcd::LoadConfigAndModel(std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml")),
        ws_(robot_.model),
        quadruped_(robot_.model) {
    const wbc::Model& model = robot_.model;
    const char* wheels[4] = {"lf_wheel", "rf_wheel", "lh_wheel", "rh_wheel"};
    for (int k = 0; k < 4; ++k)
      info_.wheel_bodies[static_cast<std::size_t>(k)] = model.FindJoint(wheels[k]);
    info_.end_effector_frame = model.FindFrame("arm_ee");
    reference_.posture = robot_.config.robot.nominal_posture;
  }

  const wbc::Model& model() const { return robot_.model; }

  std::unique_ptr<wbc::Task> Make(const std::string& type, int dim) const {
    wbc::TaskConfig c;
    c.name = type;
    c.type = type;
    c.weight = Eigen::VectorXd::Ones(dim);
    c.kp = Eigen::VectorXd::Ones(dim);
    c.kd = Eigen::VectorXd::Ones(dim);
    return wbc::MakeTask(robot_.model, info_, c);
  }

  Evaluation Evaluate(wbc::Task* task, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    wbc::ControllerState state;
    state.q = q;
    state.v = v;
    wbc::ForwardKinematics(model(), q, v, &ws_);
    wbc::CrbaAtPlacements(model(), &ws_);
    wbc::ComputeCentroidal(model(), ws_, wbc::BodySubset::kQuadruped, &quadruped_);
    const wbc::TaskContext ctx{model(), ws_, quadruped_, state, reference_};
    Evaluation e;
    e.J.resize(task->dim(), model().nv());
    e.Jd_qd.resize(task->dim());
    Eigen::VectorXd xdd(task->dim());
    task->Compute(ctx, e.J, e.Jd_qd, xdd);
    e.error = task->error();
    return e;
  }

 private:
  wbcd::LoadedRobot robot_;
  wbc::Workspace ws_;
  wbc::Centroidal quadruped_;
  wbc::TaskRobotInfo info_;
  wbc::ControllerReference reference_;
};

struct Case {
  const char* type;
  int dim;                  // entries of the gains in the configuration
  int position_rows_begin;  // rows whose error is a position (its rate is -J v)
};

TEST(Tasks, JdotVAndJacobianAgainstFiniteDifferences) {
  TaskFixture f;
  const wbc::Model& model = f.model();
  const std::vector<Case> cases = {{"com", 6, 3},          {"wheels", 4, 0},
                                   {"end_effector", 6, 3}, {"base_orientation", 3, 3},
                                   {"suspension", 4, 0},   {"posture", 22, 0}};
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q = model.NeutralConfiguration();
    q(2) = 0.5785;
    q.segment<4>(3) =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * u(rng), Eigen::Vector3d::UnitY())).coeffs();
    for (int j = 0; j < model.num_joints(); ++j) q(7 + j) = 0.5 * u(rng);
    q(7 + 2) = -1.5;  // knees bent, inside their limits
    Eigen::VectorXd v(model.nv());
    for (int i = 0; i < model.nv(); ++i) v(i) = u(rng);
    Eigen::VectorXd q_plus(model.nq()), q_minus(model.nq());
    wbc::Integrate(model, q, v, h, q_plus);
    wbc::Integrate(model, q, v, -h, q_minus);
    for (const Case& c : cases) {
      auto task = f.Make(c.type, c.dim);
      const Evaluation e0 = f.Evaluate(task.get(), q, v);
      const Evaluation ep = f.Evaluate(task.get(), q_plus, v);
      const Evaluation em = f.Evaluate(task.get(), q_minus, v);
      // Central differences: truncation O(h^2 |d3|), rounding O(eps |J v| / h) ~ 1e-10 here.
      const Eigen::VectorXd jdot_fd = (ep.J * v - em.J * v) / (2.0 * h);
      EXPECT_LT((jdot_fd - e0.Jd_qd).norm(), 1e-6 * (1.0 + e0.Jd_qd.norm()))
          << c.type << " trial " << trial << "\nfd  " << jdot_fd.transpose() << "\nJdv "
          << e0.Jd_qd.transpose();
      const int rows = task->dim() - c.position_rows_begin;
      if (rows > 0) {
        const Eigen::VectorXd rate_fd =
            -(ep.error - em.error).tail(rows) / (2.0 * h);  // error = reference - x
        const Eigen::VectorXd Jv = (e0.J * v).tail(rows);
        EXPECT_LT((rate_fd - Jv).norm(), 1e-6 * (1.0 + Jv.norm())) << c.type << " trial " << trial;
      }
    }
  }
}

TEST(WheelContact, TiltedGroundNormalAgainstFiniteDifferences) {
  // On a slope (n tilted by 0.2 rad about x), Jcd v is still d/dt (Jc(q(t)) v) with the contact
  // point re-found at each sample, and the contact point is the wheel's point furthest along -n.
  TaskFixture f;
  const wbc::Model& model = f.model();
  const Eigen::Vector3d n =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q = model.NeutralConfiguration();
  for (int j = 0; j < model.num_joints(); ++j) q(7 + j) = 0.3 * u(rng);
  q(7 + 2) = -1.2;
  Eigen::VectorXd v(model.nv());
  for (int i = 0; i < model.nv(); ++i) v(i) = u(rng);
  constexpr double h = 1e-6;
  Eigen::VectorXd q_plus(model.nq()), q_minus(model.nq());
  wbc::Integrate(model, q, v, h, q_plus);
  wbc::Integrate(model, q, v, -h, q_minus);
  const int body = model.FindJoint("lf_wheel");
  wbc::Workspace ws(model);
  const auto Jc_at = [&](const Eigen::VectorXd& qq) {
    wbc::ForwardKinematics(model, qq, v, &ws);
    Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, model.nv());
    wbc::WheelContactJacobian(model, ws, body, 0.1, J, n);
    return Eigen::MatrixXd(J);
  };
  const Eigen::Vector3d fd = (Jc_at(q_plus) * v - Jc_at(q_minus) * v) / (2.0 * h);
  wbc::ForwardKinematics(model, q, v, &ws);
  const Eigen::Vector3d jdv = wbc::WheelContactJdotV(model, ws, body, 0.1, n);
  EXPECT_LT((fd - jdv).norm(), 1e-6 * (1.0 + jdv.norm())) << fd.transpose() << "\n"
                                                          << jdv.transpose();
  const Eigen::Vector3d C = ws.X_WB[static_cast<std::size_t>(body)].translation();
  const Eigen::Vector3d P = wbc::WheelContactPoint(model, ws, body, 0.1, n);
  const Eigen::Vector3d axis =
      ws.X_WB[static_cast<std::size_t>(body)].rotation() * Eigen::Vector3d::UnitY();
  EXPECT_NEAR((P - C).norm(), 0.1, 1e-12);
  EXPECT_NEAR((P - C).dot(axis), 0.0, 1e-12);  // on the rim, in the wheel plane
  for (int k = 0; k < 36; ++k) {               // no rim point lies further along -n
    const Eigen::Vector3d rim = Eigen::AngleAxisd(k * M_PI / 18.0, axis) * (P - C);
    EXPECT_LE(-(rim).dot(n), -(P - C).dot(n) + 1e-12);
  }
}

TEST(Tasks, SuspensionDependsOnTheLegsOnly) {
  TaskFixture f;
  auto task = f.Make("suspension", 4);
  Eigen::VectorXd q = f.model().NeutralConfiguration();
  q.tail(f.model().num_joints()).setConstant(0.2);
  q(7 + 2) = -1.0;
  const Evaluation e = f.Evaluate(task.get(), q, Eigen::VectorXd::Zero(f.model().nv()));
  EXPECT_LT(e.J.leftCols(6).norm(), 1e-12);    // base
  EXPECT_LT(e.J.rightCols(10).norm(), 1e-12);  // wheels and arm
  EXPECT_GT(e.J.middleCols(6, 12).norm(), 0.1);
}

TEST(Tasks, UnknownTypeIsAConfigError) {
  TaskFixture f;
  EXPECT_THROW(f.Make("juggling", 3), wbc::ConfigError);
  EXPECT_THROW(f.Make("com", 5), wbc::ConfigError);
}

}  // namespace
