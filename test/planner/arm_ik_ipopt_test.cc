// Cross-check of the damped-least-squares ArmIk against Ipopt on the same problem: minimise
// 1/2 |p* - p(q)|^2 + 1/2 |log(R* R(q)')|^2 over the arm joints within their limits (Ipopt's
// bounds). For reachable targets both must reach them; for a target that the joint limits make
// unreachable, the DLS result (clamped iterates) must be as good as Ipopt's optimum.

#include <gtest/gtest.h>
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <random>

#include "daemon/config/config.h"
#include "planner/arm_ik.h"
#include "test/planner/arm_ik_fixture.h"
#include "wbc/controller/tasks.h"

namespace {

using wbcd::planner::ArmIk;
using wbcd::planner::Pose;

double Residual(ArmIk& ik, const Pose& target, const Eigen::VectorXd& q) {
  const Pose now = ik.Forward(q);
  const Eigen::Vector3d e_R =
      wbc::RotationError(target.R.toRotationMatrix(), now.R.toRotationMatrix());
  return 0.5 * ((target.p - now.p).squaredNorm() + e_R.squaredNorm());
}

// The IK as a bound-constrained NLP; the gradient by central differences of the FK (the test
// checks the DLS, not Ipopt's derivatives), the Hessian by L-BFGS.
class IkNlp final : public Ipopt::TNLP {
 public:
  IkNlp(ArmIk& ik, const Pose& target, const Eigen::VectorXd& start)
      : ik_(ik), target_(target), x_(start) {}
  const Eigen::VectorXd& solution() const { return x_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Ipopt::Index>(x_.size());
    m = 0;
    nnz_jac = 0;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index,
                       Ipopt::Number*, Ipopt::Number*) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_l[i] = ik_.lower()(i);
      x_u[i] = ik_.upper()(i);
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    for (Ipopt::Index i = 0; i < n; ++i) x[i] = x_(i);
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = Residual(ik_, target_, Eigen::Map<const Eigen::VectorXd>(x, n));
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(x, n);
    const double h = 1e-7;
    for (Ipopt::Index i = 0; i < n; ++i) {
      const double qi = q(i);
      q(i) = qi + h;
      const double fp = Residual(ik_, target_, q);
      q(i) = qi - h;
      const double fm = Residual(ik_, target_, q);
      q(i) = qi;
      g[i] = (fp - fm) / (2.0 * h);
    }
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Number*) override {
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index*, Ipopt::Index*, Ipopt::Number*) override {
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

 private:
  ArmIk& ik_;
  Pose target_;
  Eigen::VectorXd x_;
};

Eigen::VectorXd SolveWithIpopt(ArmIk& ik, const Pose& target, const Eigen::VectorXd& start) {
  Ipopt::SmartPtr<IkNlp> nlp = new IkNlp(ik, target, start);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-12);
  app->Options()->SetIntegerValue("max_iter", 500);
  EXPECT_EQ(app->Initialize(), Ipopt::Solve_Succeeded);
  app->OptimizeTNLP(nlp);
  return nlp->solution();
}

using ArmIkIpoptTest = wbcd::test::ArmIkFixture;

TEST_F(ArmIkIpoptTest, BothReachTheDoorMissionsPreContactPose) {
  // The door mission's pre-contact pose in the base frame (config/scenarios/door.yaml):
  // 0.55 m ahead, 0.55 m left, 0.22 m above the base origin, tool pointing forward.
  const Pose target{Eigen::Vector3d(0.55, 0.55, 0.2215),
                    wbcd::planner::ToolFacing(Eigen::Vector3d::UnitX())};
  Eigen::VectorXd q_dls = NominalArm();
  const wbcd::planner::ArmIkResult r = ik_.Solve(target, q_dls);
  const Eigen::VectorXd q_ipopt = SolveWithIpopt(ik_, target, NominalArm());
  EXPECT_TRUE(r.converged) << r.position_error_m << " m, " << r.rotation_error_rad << " rad";
  EXPECT_LT(Residual(ik_, target, q_ipopt), 1e-8);
  EXPECT_LT(Residual(ik_, target, q_dls), 1e-8);
}

TEST_F(ArmIkIpoptTest, AgreeOnRandomReachableTargets) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> delta(-0.4, 0.4);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q_true = NominalArm();
    for (int k = 0; k < q_true.size(); ++k) {
      q_true(k) = std::clamp(q_true(k) + delta(rng), ik_.lower()(k), ik_.upper()(k));
    }
    const Pose target = ik_.Forward(q_true);
    Eigen::VectorXd q_dls = NominalArm();
    ik_.Solve(target, q_dls);
    const Eigen::VectorXd q_ipopt = SolveWithIpopt(ik_, target, NominalArm());
    EXPECT_LT(Residual(ik_, target, q_ipopt), 1e-8) << "trial " << trial;
    EXPECT_LT(Residual(ik_, target, q_dls), 1e-8) << "trial " << trial;
  }
}

// A point 0.15 m from the shoulder needs the elbow folded beyond its 2.6 rad limit: neither
// reaches it, and the clamped DLS is within 10 % (plus 1e-6) of Ipopt's constrained optimum.
TEST_F(ArmIkIpoptTest, UnreachableBecauseOfLimitsDlsIsAsGoodAsIpopt) {
  const Pose target{Eigen::Vector3d(0.35, 0.1, 0.25),
                    wbcd::planner::ToolFacing(Eigen::Vector3d::UnitX())};
  Eigen::VectorXd q_dls = NominalArm();
  const wbcd::planner::ArmIkResult r = ik_.Solve(target, q_dls);
  const Eigen::VectorXd q_ipopt = SolveWithIpopt(ik_, target, NominalArm());
  const double f_ipopt = Residual(ik_, target, q_ipopt);
  const double f_dls = Residual(ik_, target, q_dls);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(f_ipopt, 1e-6) << "the target should be out of reach";
  EXPECT_LE(f_dls, 1.1 * f_ipopt + 1e-6) << "DLS " << f_dls << " vs Ipopt " << f_ipopt;
}

}  // namespace
