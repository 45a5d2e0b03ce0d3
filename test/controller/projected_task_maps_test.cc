// Algorithm 1 with the contact-consistent metric in its projected form (ProjectedTaskMaps, what
// NullspaceTaskMaps::Compute runs) against the printed recursion (ComputeRecursive): the same
// ranks, maps and L_i|pre J_i|pre within rounding, with full-rank and conflicting tasks, both
// truncation rules, every number of wheel contacts, and selection-matrix tasks like the wheels
// and the posture of the door stack.

#include "wbc/controller/projected_task_maps.h"

#include <gtest/gtest.h>

#include <string>

#include "test/controller/random_dynamics.h"
#include "test/support/no_alloc_guard.h"
#include "wbc/controller/nullspace_task_maps.h"

namespace {

constexpr int kNv = 28;

// The door stack's shape: CoM 6 (dense), wheels 4 (selection), end effector 6 (dense), posture
// 18 (selection of the joints that are not wheels).
struct Stack {
  wbc::NullspaceTaskMaps::MatrixSN J;
  wbc::NullspaceTaskMaps::VectorS Jd_qd;
  int rows[5] = {0, 6, 10, 16, 34};
};

Stack DoorShapedStack(std::mt19937* rng) {
  Stack s;
  s.J.setZero(34, kNv);
  s.J.topRows(6) = wbcd::test::RandomMatrix(6, kNv, rng);
  for (int w = 0; w < 4; ++w) s.J(6 + w, 6 + 4 * w + 3) = 1.0;  // a wheel joint per leg
  s.J.middleRows(10, 6) = wbcd::test::RandomMatrix(6, kNv, rng);
  int row = 16;
  for (int j = 6; j < kNv; ++j) {
    const bool wheel = j < 22 && (j - 6) % 4 == 3;
    if (!wheel) s.J(row++, j) = 1.0;
  }
  s.Jd_qd = wbcd::test::RandomMatrix(34, 1, rng);
  return s;
}

struct Case {
  wbc::TruncationRule rule;
  double threshold;
};

class ProjectedVsRecursive : public ::testing::TestWithParam<Case> {};

void ExpectSameMaps(const wbc::NullspaceTaskMaps& a, const wbc::NullspaceTaskMaps& b,
                    const Stack& s, const std::string& what) {
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(a.rank(i), b.rank(i)) << what << ", task " << i;
  }
  const Eigen::MatrixXd A_a = a.A_T();
  const Eigen::MatrixXd A_b = b.A_T();
  EXPECT_LT((A_a - A_b).norm(), 1e-9 * (1.0 + A_b.norm())) << what;
  const Eigen::VectorXd B_a = a.B();
  const Eigen::VectorXd B_b = b.B();
  EXPECT_LT((B_a - B_b).norm(), 1e-9 * (1.0 + B_b.norm())) << what;
  const Eigen::MatrixXd F_a = a.L_Jpre().topRows(s.rows[3]);
  const Eigen::MatrixXd F_b = b.L_Jpre().topRows(s.rows[3]);
  EXPECT_LT((F_a - F_b).norm(), 1e-9 * (1.0 + F_b.norm())) << what;
}

TEST_P(ProjectedVsRecursive, SameRanksMapsAndProjectedForces) {
  std::mt19937 rng(21);
  for (int contacts = 0; contacts <= 4; ++contacts) {
    for (int conflict = 0; conflict < 3; ++conflict) {
      const auto d = wbcd::test::MakeRandomDynamics(kNv, 3 * contacts, &rng);
      Stack s = DoorShapedStack(&rng);
      if (conflict == 1) {
        // End-effector rows that repeat what the CoM task decides: truncated in the recursion.
        s.J.row(10) = s.J.row(0);
        s.J.row(11) = s.J.row(2) - 3.0 * s.J.row(4);
      } else if (conflict == 2) {
        // Nearly repeated (a 1 % difference): kept by the trace rule, cut by the task inertia's.
        s.J.row(10) = s.J.row(0) + 0.01 * wbcd::test::RandomMatrix(1, kNv, &rng);
      }
      wbc::ContactElimination elim(kNv);
      ASSERT_TRUE(elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd));
      wbc::NullspaceTaskMaps projected(kNv);
      wbc::NullspaceTaskMaps recursive(kNv);
      for (wbc::NullspaceTaskMaps* maps : {&projected, &recursive}) {
        maps->set_truncation(GetParam().rule);
        maps->set_compute_projected_forces(true);
      }
      ASSERT_TRUE(
          projected.Compute(d.M_inv, d.h, elim, s.J, s.Jd_qd, s.rows, 4, GetParam().threshold));
      ASSERT_TRUE(recursive.ComputeRecursive(d.M_inv, d.h, elim, s.J, s.Jd_qd, s.rows, 4,
                                             GetParam().threshold));
      ExpectSameMaps(projected, recursive, s,
                     std::to_string(contacts) + " contacts, conflict " + std::to_string(conflict));
      if (conflict == 1) {
        EXPECT_LT(recursive.rank(2), 6) << "the conflict was not truncated";
      }
    }
  }
}

TEST_P(ProjectedVsRecursive, WithoutProjectedForcesTheMapsAreTheSame) {
  // The last task's shortcut (only P, no root) on both sides.
  std::mt19937 rng(22);
  const auto d = wbcd::test::MakeRandomDynamics(kNv, 6, &rng);  // two wheels: posture keeps some
  const Stack s = DoorShapedStack(&rng);
  wbc::ContactElimination elim(kNv);
  ASSERT_TRUE(elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd));
  wbc::NullspaceTaskMaps projected(kNv);
  wbc::NullspaceTaskMaps recursive(kNv);
  projected.set_truncation(GetParam().rule);
  recursive.set_truncation(GetParam().rule);
  ASSERT_TRUE(projected.Compute(d.M_inv, d.h, elim, s.J, s.Jd_qd, s.rows, 4, GetParam().threshold));
  ASSERT_TRUE(recursive.ComputeRecursive(d.M_inv, d.h, elim, s.J, s.Jd_qd, s.rows, 4,
                                         GetParam().threshold));
  EXPECT_GT(recursive.rank(3), 0);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(projected.rank(i), recursive.rank(i)) << "task " << i;
  const Eigen::MatrixXd A_a = projected.A_T();
  const Eigen::MatrixXd A_b = recursive.A_T();
  EXPECT_LT((A_a - A_b).norm(), 1e-9 * (1.0 + A_b.norm()));
}

INSTANTIATE_TEST_SUITE_P(BothRules, ProjectedVsRecursive,
                         ::testing::Values(Case{wbc::TruncationRule::kTrace, 1e-6},
                                           Case{wbc::TruncationRule::kTaskInertia, 0.05}));

TEST(ProjectedTaskMaps, AllocatesNothing) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "sanitizer build";
  std::mt19937 rng(23);
  const auto d = wbcd::test::MakeRandomDynamics(kNv, 12, &rng);
  Stack s = DoorShapedStack(&rng);
  s.J.row(10) = s.J.row(0);  // a truncated direction too
  wbc::ContactElimination elim(kNv);
  wbc::NullspaceTaskMaps maps(kNv);
  maps.set_compute_projected_forces(true);
  wbcd::test::NoAllocGuard guard;
  wbcd::test::SetEigenMallocAllowed(false);
  for (const auto rule : {wbc::TruncationRule::kTrace, wbc::TruncationRule::kTaskInertia}) {
    maps.set_truncation(rule);
    for (int i = 0; i < 5; ++i) {
      elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd);
      maps.Compute(d.M_inv, d.h, elim, s.J, s.Jd_qd, s.rows, 4, 0.05);
      maps.ComputeRecursive(d.M_inv, d.h, elim, s.J, s.Jd_qd, s.rows, 4, 0.05);
    }
  }
  wbcd::test::SetEigenMallocAllowed(true);
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
