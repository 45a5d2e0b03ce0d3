// Algorithm 1: with full-rank tasks the recursive maps give the exact task accelerations of the
// constrained dynamics; a task that conflicts with a higher one loses exactly the conflicting
// directions (eq. 20).

#include "wbc/controller/nullspace_task_maps.h"

#include <gtest/gtest.h>

#include "test/controller/random_dynamics.h"
#include "test/support/no_alloc_guard.h"

namespace {

constexpr int kNv = 28;
constexpr int kNa = 22;
constexpr double kThreshold = 1e-9;

struct Stack {
  wbc::NullspaceTaskMaps::MatrixSN J;
  wbc::NullspaceTaskMaps::VectorS Jd_qd;
  int rows[4] = {0, 6, 10, 16};  // CoM 6, wheels 4, end effector 6: the paper's K = 3
};

Stack RandomStack(std::mt19937* rng) {
  Stack s;
  s.J = wbcd::test::RandomMatrix(16, kNv, rng);
  s.Jd_qd = wbcd::test::RandomMatrix(16, 1, rng);
  return s;
}

TEST(NullspaceTaskMaps, FirstTaskIsTheExactTaskAcceleration) {
  std::mt19937 rng(1);
  const auto d = wbcd::test::MakeRandomDynamics(kNv, 12, &rng);
  const Stack s = RandomStack(&rng);
  wbc::ContactElimination elim(kNv);
  ASSERT_TRUE(elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd));
  wbc::NullspaceTaskMaps maps(kNv);
  ASSERT_TRUE(maps.Compute(d.M_inv, d.h, elim, s.J, s.Jd_qd, s.rows, 3, kThreshold));
  const Eigen::MatrixXd J1 = s.J.topRows(6);
  const Eigen::MatrixXd A1 = maps.A_T().topRows(6);
  const Eigen::VectorXd B1 = maps.B().head(6);
  EXPECT_LT((A1 - J1 * elim.Aq_T()).norm(), 1e-9 * (1.0 + A1.norm()));
  EXPECT_LT((B1 - (J1 * elim.Bq() + s.Jd_qd.head(6))).norm(), 1e-9 * (1.0 + B1.norm()));
}

class EveryMetric : public ::testing::TestWithParam<wbc::NullspaceMetric> {};

TEST_P(EveryMetric, FullRankMapsAreExactForEveryTaskAndContactSet) {
  std::mt19937 rng(2);
  for (int contacts = 0; contacts <= 4; ++contacts) {
    const auto d = wbcd::test::MakeRandomDynamics(kNv, 3 * contacts, &rng);
    const Stack s = RandomStack(&rng);
    wbc::ContactElimination elim(kNv);
    ASSERT_TRUE(elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd));
    wbc::NullspaceTaskMaps maps(kNv);
    maps.set_metric(GetParam());
    ASSERT_TRUE(maps.Compute(d.M_inv, d.h, elim, s.J, s.Jd_qd, s.rows, 3, kThreshold));
    const Eigen::MatrixXd J = s.J;
    const Eigen::MatrixXd exact_A = J * elim.Aq_T();
    const Eigen::VectorXd exact_B = J * elim.Bq() + Eigen::VectorXd(s.Jd_qd);
    for (int i = 0; i < 3; ++i) {
      const int r = s.rows[i];
      const int m = s.rows[i + 1] - r;
      EXPECT_EQ(maps.rank(i), m);
      const Eigen::MatrixXd A = maps.A_T().middleRows(r, m);
      const Eigen::VectorXd B = maps.B().segment(r, m);
      EXPECT_LT((A - exact_A.middleRows(r, m)).norm(), 1e-8 * (1.0 + A.norm()))
          << "task " << i << ", " << contacts << " contacts";
      EXPECT_LT((B - exact_B.segment(r, m)).norm(), 1e-8 * (1.0 + B.norm()))
          << "task " << i << ", " << contacts << " contacts";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(NullspaceTaskMaps, EveryMetric,
                         ::testing::Values(wbc::NullspaceMetric::kInverseInertia,
                                           wbc::NullspaceMetric::kContactConsistent));

TEST(NullspaceTaskMaps, ContactConsistentMetricIsTheConstrainedInverseInertia) {
  // qdd = Phi (S' tau - h) + ContactAcceleration() is the constrained dynamics, and Phi Jc' = 0:
  // no contact force moves the robot through Phi.
  std::mt19937 rng(8);
  const auto d = wbcd::test::MakeRandomDynamics(kNv, 12, &rng);
  wbc::ContactElimination elim(kNv);
  ASSERT_TRUE(elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd));
  const Eigen::MatrixXd Phi = elim.Phi();
  EXPECT_LT((Phi * Eigen::MatrixXd(d.Jc).transpose()).norm(), 1e-10);
  EXPECT_LT((Phi - Phi.transpose()).norm(), 1e-12);
  const Eigen::VectorXd tau = wbcd::test::RandomMatrix(kNa, 1, &rng);
  Eigen::VectorXd f = -Eigen::VectorXd(d.h);
  f.tail(kNa) += tau;
  const Eigen::VectorXd qdd = Phi * f + Eigen::VectorXd(elim.ContactAcceleration());
  EXPECT_LT((qdd - (elim.Aq_T() * tau + elim.Bq())).norm(), 1e-9 * (1.0 + qdd.norm()));
}

TEST(NullspaceTaskMaps, ConflictingDirectionsAreTruncated) {
  std::mt19937 rng(4);
  const auto d = wbcd::test::MakeRandomDynamics(kNv, 12, &rng);
  Stack s = RandomStack(&rng);
  // Two of the wheel task's rows ask for what the CoM task already decides.
  s.J.row(6) = s.J.row(0);
  s.J.row(7) = s.J.row(3) - 2.0 * s.J.row(1);
  wbc::ContactElimination elim(kNv);
  ASSERT_TRUE(elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd));
  wbc::NullspaceTaskMaps maps(kNv);
  ASSERT_TRUE(maps.Compute(d.M_inv, d.h, elim, s.J, s.Jd_qd, s.rows, 3, 1e-6));
  EXPECT_EQ(maps.rank(0), 6);
  EXPECT_EQ(maps.rank(1), 2);
  EXPECT_EQ(maps.rank(2), 6);
  // The conflicting rows' map is no longer the true acceleration of those rows: it is removed
  // from the task so that it cannot compete with the CoM task in the QP.
  const Eigen::MatrixXd exact_A = s.J.middleRows(6, 4) * elim.Aq_T();
  const Eigen::MatrixXd A = maps.A_T().middleRows(6, 4);
  EXPECT_GT((A - exact_A).norm(), 1e-3 * exact_A.norm());
}

TEST(NullspaceTaskMaps, TaskWithNoFreedomLeftHasRankZero) {
  // 12 contact rows leave 16 free directions under the contact-consistent metric; the three
  // higher tasks take all 16, so a fourth task has none: rank 0 and a zero map, not the
  // round-off directions of its projection.
  std::mt19937 rng(12);
  const auto d = wbcd::test::MakeRandomDynamics(kNv, 12, &rng);
  Stack s = RandomStack(&rng);
  s.J.conservativeResize(26, kNv);
  s.J.bottomRows(10) = wbcd::test::RandomMatrix(10, kNv, &rng);
  s.Jd_qd.conservativeResize(26);
  s.Jd_qd.tail(10).setZero();
  const int rows[5] = {0, 6, 10, 16, 26};
  wbc::ContactElimination elim(kNv);
  ASSERT_TRUE(elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd));
  wbc::NullspaceTaskMaps maps(kNv);
  ASSERT_TRUE(maps.Compute(d.M_inv, d.h, elim, s.J, s.Jd_qd, rows, 4, 1e-9));
  EXPECT_EQ(maps.rank(2), 6);
  EXPECT_EQ(maps.rank(3), 0);
  EXPECT_EQ(maps.A_T().bottomRows(10).norm(), 0.0);
  EXPECT_EQ(maps.B().tail(10).norm(), 0.0);
}

TEST(NullspaceTaskMaps, AllocatesNothing) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "sanitizer build";
  std::mt19937 rng(9);
  const auto d = wbcd::test::MakeRandomDynamics(kNv, 12, &rng);
  const Stack s = RandomStack(&rng);
  wbc::ContactElimination elim(kNv);
  wbc::NullspaceTaskMaps maps(kNv);
  wbcd::test::NoAllocGuard guard;
  wbcd::test::SetEigenMallocAllowed(false);
  for (int i = 0; i < 10; ++i) {
    elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd);
    maps.Compute(d.M_inv, d.h, elim, s.J, s.Jd_qd, s.rows, 3, kThreshold);
  }
  wbcd::test::SetEigenMallocAllowed(true);
  EXPECT_EQ(guard.count(), 0);
}

// The unit-consistent rule of eq. (20): full-rank maps stay exact, conflicting directions are
// truncated, and what is truncated does not depend on the units of a task's rows.
TEST(TaskInertiaTruncation, FullRankMapsStayExact) {
  std::mt19937 rng(2);
  for (int contacts = 0; contacts <= 4; ++contacts) {
    const auto d = wbcd::test::MakeRandomDynamics(kNv, 3 * contacts, &rng);
    const Stack s = RandomStack(&rng);
    wbc::ContactElimination elim(kNv);
    ASSERT_TRUE(elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd));
    wbc::NullspaceTaskMaps maps(kNv);
    maps.set_truncation(wbc::TruncationRule::kTaskInertia);
    ASSERT_TRUE(maps.Compute(d.M_inv, d.h, elim, s.J, s.Jd_qd, s.rows, 3, 1e-9));
    const Eigen::MatrixXd J = s.J;
    const Eigen::MatrixXd exact_A = J * elim.Aq_T();
    const Eigen::VectorXd exact_B = J * elim.Bq() + Eigen::VectorXd(s.Jd_qd);
    EXPECT_LT((Eigen::MatrixXd(maps.A_T()) - exact_A).norm(), 1e-8 * (1.0 + exact_A.norm()))
        << contacts << " contacts";
    EXPECT_LT((Eigen::VectorXd(maps.B()) - exact_B).norm(), 1e-8 * (1.0 + exact_B.norm()))
        << contacts << " contacts";
  }
}

TEST(TaskInertiaTruncation, TruncatesTheSameDirectionsWhateverTheRowUnits) {
  std::mt19937 rng(4);
  const auto d = wbcd::test::MakeRandomDynamics(kNv, 12, &rng);
  Stack s = RandomStack(&rng);
  // Two wheel rows nearly repeat the CoM task's (1 % of a random row added), so the CoM leaves
  // them almost no freedom of their own.
  s.J.row(6) = s.J.row(0) + 0.01 * wbcd::test::RandomMatrix(1, kNv, &rng);
  s.J.row(7) = s.J.row(3) - 2.0 * s.J.row(1) + 0.01 * wbcd::test::RandomMatrix(1, kNv, &rng);
  Stack scaled = s;
  // The same tasks in other units: a row in mm/s^2 instead of m/s^2, another in mrad.
  scaled.J.row(8) *= 1000.0;
  scaled.Jd_qd(8) *= 1000.0;
  scaled.J.row(12) *= 1e-3;
  scaled.Jd_qd(12) *= 1e-3;
  wbc::ContactElimination elim(kNv);
  ASSERT_TRUE(elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd));
  wbc::NullspaceTaskMaps a(kNv);
  wbc::NullspaceTaskMaps b(kNv);
  a.set_truncation(wbc::TruncationRule::kTaskInertia);
  b.set_truncation(wbc::TruncationRule::kTaskInertia);
  ASSERT_TRUE(a.Compute(d.M_inv, d.h, elim, s.J, s.Jd_qd, s.rows, 3, 0.05));
  ASSERT_TRUE(b.Compute(d.M_inv, d.h, elim, scaled.J, scaled.Jd_qd, scaled.rows, 3, 0.05));
  EXPECT_EQ(a.rank(1), 2);
  EXPECT_EQ(b.rank(1), 2);
  // The maps are the same up to the rows' units.
  Eigen::MatrixXd A_b = b.A_T();
  A_b.row(8) /= 1000.0;
  A_b.row(12) *= 1000.0;
  EXPECT_LT((A_b - Eigen::MatrixXd(a.A_T())).norm(), 1e-7 * a.A_T().norm());
  // The trace rule at the same conflict keeps everything at its threshold 1e-6 (the conflict is
  // a 1e-4 share of the rows' inverse inertia, far above 1e-6 of the trace).
  wbc::NullspaceTaskMaps trace(kNv);
  ASSERT_TRUE(trace.Compute(d.M_inv, d.h, elim, s.J, s.Jd_qd, s.rows, 3, 1e-6));
  EXPECT_EQ(trace.rank(1), 4);
}

TEST(TaskInertiaTruncation, AllocatesNothing) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "sanitizer build";
  std::mt19937 rng(9);
  const auto d = wbcd::test::MakeRandomDynamics(kNv, 12, &rng);
  const Stack s = RandomStack(&rng);
  wbc::ContactElimination elim(kNv);
  wbc::NullspaceTaskMaps maps(kNv);
  maps.set_truncation(wbc::TruncationRule::kTaskInertia);
  wbcd::test::NoAllocGuard guard;
  wbcd::test::SetEigenMallocAllowed(false);
  for (int i = 0; i < 10; ++i) {
    elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd);
    maps.Compute(d.M_inv, d.h, elim, s.J, s.Jd_qd, s.rows, 3, 0.05);
  }
  wbcd::test::SetEigenMallocAllowed(true);
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
