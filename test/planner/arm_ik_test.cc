// ArmIk: round trips through the forward kinematics from random arm configurations, joint limits
// respected by every result, an unreachable target reported (not converged, the residual), and
// Solve allocation-free.

#include "planner/arm_ik.h"
#include "test/planner/arm_ik_fixture.h"

#include <gtest/gtest.h>

#include <random>

#include "daemon/config/config.h"
#include "test/support/no_alloc_guard.h"

namespace {

using wbcd::planner::ArmIk;
using wbcd::planner::Pose;

using ArmIkTest = wbcd::test::ArmIkFixture;

TEST_F(ArmIkTest, ArmIsTheSixJointsAfterArm1) {
  ASSERT_EQ(ik_.num_arm_joints(), 6);
  const std::vector<std::string> names = robot_.model.JointNames();
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(names[static_cast<std::size_t>(ik_.joint_index(k))], "arm_" + std::to_string(k + 1));
  }
}

// Targets made by FK from random configurations near the nominal one are reached from the
// nominal posture; every solution is inside the limits.
TEST_F(ArmIkTest, ReachesPosesOfRandomConfigurations) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> delta(-0.6, 0.6);
  int converged = 0;
  const int trials = 50;
  for (int trial = 0; trial < trials; ++trial) {
    Eigen::VectorXd q_true = NominalArm();
    for (int k = 0; k < q_true.size(); ++k) {
      q_true(k) = std::clamp(q_true(k) + delta(rng), ik_.lower()(k), ik_.upper()(k));
    }
    const Pose target = ik_.Forward(q_true);
    Eigen::VectorXd q = NominalArm();
    const wbcd::planner::ArmIkResult r = ik_.Solve(target, q);
    EXPECT_TRUE((q.array() >= ik_.lower().array()).all() &&
                (q.array() <= ik_.upper().array()).all())
        << q.transpose();
    if (r.converged) {
      ++converged;
      const Pose reached = ik_.Forward(q);
      EXPECT_LT((reached.p - target.p).norm(), 1e-5);
      EXPECT_LT(reached.R.angularDistance(target.R), 1e-4);
    }
  }
  // DLS is local: a few far targets may need more iterations; almost all must converge.
  EXPECT_GE(converged, trials - 3);
}

TEST_F(ArmIkTest, UnreachableTargetIsReportedWithItsResidual) {
  Pose target = ik_.Forward(NominalArm());
  target.p += Eigen::Vector3d(2.0, 0.0, 0.0);  // 2 m beyond an arm of 0.87 m reach
  Eigen::VectorXd q = NominalArm();
  const wbcd::planner::ArmIkResult r = ik_.Solve(target, q);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.position_error_m, 1.0);
  EXPECT_TRUE((q.array() >= ik_.lower().array()).all() && (q.array() <= ik_.upper().array()).all());
}

TEST_F(ArmIkTest, SolveAllocatesNothing) {
  Eigen::VectorXd q_true = NominalArm();
  q_true(0) += 0.3;
  const Pose target = ik_.Forward(q_true);
  Eigen::VectorXd q = NominalArm();
  wbcd::test::NoAllocGuard guard;
  const wbcd::planner::ArmIkResult r = ik_.Solve(target, q);
  EXPECT_EQ(guard.count(), 0);
  EXPECT_TRUE(r.converged);
}

}  // namespace
