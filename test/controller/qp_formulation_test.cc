// The QP of the controller on random dynamics of TowrISIR's size: both costs reach compatible
// task references exactly, and the constraint rows mean what eq. (24)-(25) say.

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>

#include "test/controller/random_dynamics.h"
#include "test/support/no_alloc_guard.h"
#include "wbc/controller/qp_constraints.h"
#include "wbc/controller/qp_cost.h"
#include "wbc/qp/active_set_solver.h"

namespace {

constexpr int kNv = 28;
constexpr int kNa = 22;

struct Fixture {
  wbcd::test::RandomDynamics d;
  wbc::NullspaceTaskMaps::MatrixSN J;
  wbc::NullspaceTaskMaps::VectorS Jd_qd;
  wbc::NullspaceTaskMaps::VectorS xdd_ref;
  wbc::NullspaceTaskMaps::VectorS w;
  int rows[4] = {0, 6, 10, 16};
  wbc::ContactElimination elim{kNv};
  wbc::NullspaceTaskMaps maps{kNv};

  explicit Fixture(unsigned seed) {
    std::mt19937 rng(seed);
    d = wbcd::test::MakeRandomDynamics(kNv, 12, &rng);
    J = wbcd::test::RandomMatrix(16, kNv, &rng);
    Jd_qd = wbcd::test::RandomMatrix(16, 1, &rng);
    xdd_ref = wbcd::test::RandomMatrix(16, 1, &rng);
    w = wbc::NullspaceTaskMaps::VectorS::Ones(16);
    EXPECT_TRUE(elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd));
    maps.set_compute_projected_forces(true);
    EXPECT_TRUE(maps.Compute(d.M_inv, d.h, elim, J, Jd_qd, rows, 3, 1e-9));
  }

  // The true task accelerations of the constrained dynamics for a torque.
  Eigen::VectorXd TaskAccelerations(const Eigen::VectorXd& tau) const {
    const Eigen::VectorXd qdd = elim.Aq_T() * tau + elim.Bq();
    return Eigen::MatrixXd(J) * qdd + Eigen::VectorXd(Jd_qd);
  }
};

Eigen::VectorXd Minimizer(const wbc::MatrixAA& H, const wbc::VectorA& g) {
  return Eigen::MatrixXd(H).llt().solve(-Eigen::VectorXd(g));
}

TEST(OperationalSpaceCost, ReachesCompatibleReferencesExactly) {
  // 16 task rows, 22 torques, 12 contact rows: the stack is compatible.
  Fixture f(21);
  wbc::MatrixAA H;
  wbc::VectorA g;
  wbc::OperationalSpaceCost(f.maps.A_T(), f.maps.B(), f.xdd_ref, f.w, 1e-12, &H, &g);
  const Eigen::VectorXd tau = Minimizer(H, g);
  EXPECT_LT((f.TaskAccelerations(tau) - Eigen::VectorXd(f.xdd_ref)).norm(), 1e-6);
}

TEST(JointSpaceCost, ReachesCompatibleReferencesExactly) {
  Fixture f(22);
  wbc::JointSpaceCost cost(kNv);
  const double weights[3] = {1.0, 1.0, 1.0};
  wbc::MatrixAA H;
  wbc::VectorA g;
  ASSERT_TRUE(cost.Compute(f.elim, f.maps, f.xdd_ref, f.rows, 3, weights, 1e-12, &H, &g));
  const Eigen::VectorXd tau = Minimizer(H, g);
  EXPECT_LT((f.TaskAccelerations(tau) - Eigen::VectorXd(f.xdd_ref)).norm(), 1e-6);
}

TEST(JointSpaceCost, IsTheSumOfEq23) {
  // H and g against eq. (23) summed task by task: D_i = sum_{j<=i} P (L_j|pre J_j|pre)' A_j',
  // c_i = sum_{j<=i} P (L_j|pre J_j|pre)' (xdd*_j - B_j), H = sum_i w_i D_i' D_i,
  // g = -sum_i w_i D_i' c_i; distinct weights, no regularization.
  Fixture f(24);
  wbc::JointSpaceCost cost(kNv);
  const double weights[3] = {3.0, 0.5, 2.0};
  wbc::MatrixAA H;
  wbc::VectorA g;
  ASSERT_TRUE(cost.Compute(f.elim, f.maps, f.xdd_ref, f.rows, 3, weights, 0.0, &H, &g));
  const Eigen::MatrixXd P = cost.projector();
  const Eigen::MatrixXd L = f.maps.L_Jpre();
  const Eigen::MatrixXd A = f.maps.A_T();
  const Eigen::VectorXd e = Eigen::VectorXd(f.xdd_ref) - Eigen::VectorXd(f.maps.B());
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(kNa, kNa);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(kNa);
  Eigen::MatrixXd H_sum = Eigen::MatrixXd::Zero(kNa, kNa);
  Eigen::VectorXd g_sum = Eigen::VectorXd::Zero(kNa);
  for (int i = 0; i < 3; ++i) {
    const int row = f.rows[i];
    const int m = f.rows[i + 1] - row;
    const Eigen::MatrixXd Q = P * L.middleRows(row, m).transpose();
    D += Q * A.middleRows(row, m);
    c += Q * e.segment(row, m);
    H_sum += weights[i] * D.transpose() * D;
    g_sum -= weights[i] * D.transpose() * c;
  }
  EXPECT_LT((Eigen::MatrixXd(H) - H_sum).norm(), 1e-10 * H_sum.norm());
  EXPECT_LT((Eigen::VectorXd(g) - g_sum).norm(), 1e-10 * g_sum.norm());
}

TEST(JointSpaceCost, ProjectorRemovesContactForces) {
  // P Jc' = 0: a contact force produces no joint-space torque (Mistry and Righetti).
  Fixture f(23);
  wbc::JointSpaceCost cost(kNv);
  const double weights[3] = {1.0, 1.0, 1.0};
  wbc::MatrixAA H;
  wbc::VectorA g;
  ASSERT_TRUE(cost.Compute(f.elim, f.maps, f.xdd_ref, f.rows, 3, weights, 1e-9, &H, &g));
  const Eigen::MatrixXd P = cost.projector();
  EXPECT_LT((P * Eigen::MatrixXd(f.d.Jc).transpose()).norm(), 1e-9);
}

TEST(JointSpaceCost, ProjectorIsThePseudoInverseOfPqrSTimesPqrForAnyContactCount) {
  // P = pinv(Pqr S') Pqr by its definition (QR of Jc', a complete orthogonal decomposition for
  // the pseudo-inverse) against the cost's: the null-space form for 2-4 wheels, the QR path
  // for 0-1.
  for (int wheels = 0; wheels <= 4; ++wheels) {
    SCOPED_TRACE(wheels);
    std::mt19937 rng(40 + static_cast<unsigned>(wheels));
    const wbcd::test::RandomDynamics d = wbcd::test::MakeRandomDynamics(kNv, 3 * wheels, &rng);
    wbc::ContactElimination elim(kNv);
    ASSERT_TRUE(elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd));
    wbc::NullspaceTaskMaps maps(kNv);
    maps.set_compute_projected_forces(true);
    const wbc::NullspaceTaskMaps::MatrixSN J = wbcd::test::RandomMatrix(6, kNv, &rng);
    const wbc::NullspaceTaskMaps::VectorS zero = wbc::NullspaceTaskMaps::VectorS::Zero(6);
    const int rows[2] = {0, 6};
    ASSERT_TRUE(maps.Compute(d.M_inv, d.h, elim, J, zero, rows, 1, 1e-9));
    wbc::JointSpaceCost cost(kNv);
    const double weight = 1.0;
    wbc::MatrixAA H;
    wbc::VectorA g;
    ASSERT_TRUE(cost.Compute(elim, maps, zero, rows, 1, &weight, 1e-9, &H, &g));
    const int k = 3 * wheels;
    Eigen::MatrixXd Pqr = Eigen::MatrixXd::Identity(kNv, kNv);
    if (k > 0) {
      const Eigen::MatrixXd Jc_T = Eigen::MatrixXd(d.Jc).transpose();
      const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(Jc_T).householderQ();
      Pqr = Q.rightCols(kNv - k).transpose();
    }
    const Eigen::MatrixXd A = Pqr.rightCols(kNa);
    const Eigen::MatrixXd P_ref = A.completeOrthogonalDecomposition().pseudoInverse() * Pqr;
    const Eigen::MatrixXd P = cost.projector();
    EXPECT_LT((P - P_ref).norm(), 1e-9 * P_ref.norm());
  }
}

wbc::ConstraintSettings Settings() {
  wbc::ConstraintSettings s;
  s.horizon_s = 0.001;
  s.friction_mu = 0.6;
  s.normal_force_min_n = 5.0;
  s.normal_force_max_n = 800.0;
  s.q_lower = Eigen::VectorXd::Constant(kNa, -1.0);
  s.q_upper = Eigen::VectorXd::Constant(kNa, 1.0);
  s.q_lower.segment(12, 4).setConstant(-INFINITY);  // wheels are continuous
  s.q_upper.segment(12, 4).setConstant(INFINITY);
  s.qd_max = Eigen::VectorXd::Constant(kNa, 10.0);
  s.tau_max = Eigen::VectorXd::Constant(kNa, 200.0);
  return s;
}

TEST(QpConstraints, RowsAreTheQuantitiesOfEq24And25) {
  Fixture f(31);
  const wbc::QpConstraints constraints(Settings(), 4);
  EXPECT_EQ(constraints.position_rows(), 18);
  wbc::qp::QpProblem problem(constraints.dims());
  std::array<bool, 4> in_contact = {true, true, true, true};
  std::array<Eigen::Matrix3d, 4> R;
  for (auto& r : R) r = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(kNa, 0.2);
  const Eigen::VectorXd qd = Eigen::VectorXd::Constant(kNa, 0.5);
  constraints.Fill(q, qd, f.elim, in_contact, R, &problem);
  std::mt19937 rng(5);
  const Eigen::VectorXd tau = wbcd::test::RandomMatrix(kNa, 1, &rng) * 50.0;
  const Eigen::VectorXd qdd = f.elim.Aq_T() * tau + f.elim.Bq();
  const Eigen::VectorXd Fc = f.elim.Ac_T() * tau + f.elim.Bc();
  const Eigen::VectorXd row = problem.A * tau;
  // Velocity row of joint 3: qd + qdd dt <= qd_max  <=>  row <= uA.
  const int rv = constraints.velocity_row(3);
  EXPECT_NEAR((qd(3) + qdd(6 + 3) * 0.001 - 10.0) / 0.001, row(rv) - problem.uA(rv), 1e-6);
  // Normal force of wheel 2 and its band.
  const int rn = constraints.contact_row(2) + 4;
  const double fz = R[2].col(2).dot(Fc.segment(6, 3));
  EXPECT_NEAR(fz - 5.0, row(rn) - problem.lA(rn), 1e-8);
  EXPECT_NEAR(fz - 800.0, row(rn) - problem.uA(rn), 1e-8);
}

// The pyramid of wheel c is built at mu (1 - margin) s_c (docs/controller.md, "Margins"): each
// of its four rows is (t -+ mu' u)'Fc, (b -+ mu' u)'Fc with mu' that coefficient / sqrt(2).
TEST(QpConstraints, FrictionMarginAndSlipScaleTightenThePyramid) {
  Fixture f(33);
  wbc::ConstraintSettings settings = Settings();
  settings.friction_margin = 0.25;
  wbc::QpConstraints constraints(settings, 4);
  constraints.SetFrictionScale(1, 0.5);
  EXPECT_DOUBLE_EQ(constraints.EffectiveFriction(0), 0.6 * 0.75);
  EXPECT_DOUBLE_EQ(constraints.EffectiveFriction(1), 0.6 * 0.75 * 0.5);
  wbc::qp::QpProblem problem(constraints.dims());
  std::array<bool, 4> in_contact = {true, true, true, true};
  std::array<Eigen::Matrix3d, 4> R;
  for (auto& r : R) r = Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(kNa);
  constraints.Fill(q, q, f.elim, in_contact, R, &problem);
  std::mt19937 rng(7);
  const Eigen::VectorXd tau = wbcd::test::RandomMatrix(kNa, 1, &rng) * 50.0;
  const Eigen::VectorXd Fc = f.elim.Ac_T() * tau + f.elim.Bc();
  const Eigen::VectorXd row = problem.A * tau;
  for (int c = 0; c < 2; ++c) {
    const double mu = (c == 0 ? 0.45 : 0.225) / std::sqrt(2.0);
    const Eigen::Vector3d F = Fc.segment(3 * c, 3);
    const Eigen::Vector3d t = R[static_cast<std::size_t>(c)].col(0);
    const Eigen::Vector3d u = R[static_cast<std::size_t>(c)].col(2);
    const int r = constraints.contact_row(c);
    // Row 0: (t - mu' u)'F <= 0, written as A tau <= uA.
    EXPECT_NEAR((t - mu * u).dot(F), row(r) - problem.uA(r), 1e-8) << c;
    EXPECT_NEAR((t + mu * u).dot(F), row(r + 1) - problem.lA(r + 1), 1e-8) << c;
  }
  // Back to 1: the same rows as without the scale.
  constraints.SetFrictionScale(1, 1.0);
  EXPECT_DOUBLE_EQ(constraints.EffectiveFriction(1), constraints.EffectiveFriction(0));
}

TEST(QpConstraints, SolvedTorquesRespectLimitsAndFrictionPyramid) {
  Fixture f(41);
  const wbc::ConstraintSettings settings = Settings();
  const wbc::QpConstraints constraints(settings, 4);
  wbc::qp::QpProblem problem(constraints.dims());
  std::array<bool, 4> in_contact = {true, true, true, true};
  std::array<Eigen::Matrix3d, 4> R;
  for (auto& r : R) r.setIdentity();
  constraints.Fill(Eigen::VectorXd::Zero(kNa), Eigen::VectorXd::Zero(kNa), f.elim, in_contact, R,
                   &problem);
  wbc::MatrixAA H;
  wbc::VectorA g;
  // Ask for large accelerations so that constraints must be active.
  f.xdd_ref *= 1e3;
  wbc::OperationalSpaceCost(f.maps.A_T(), f.maps.B(), f.xdd_ref, f.w, 1e-6, &H, &g);
  problem.H = H;
  problem.g = g;
  wbc::qp::ActiveSetSolver solver(constraints.dims());
  wbc::qp::QpResult result(constraints.dims());
  ASSERT_EQ(solver.Solve(problem, &result), wbc::qp::QpStatus::kOptimal);
  EXPECT_GT(result.active.size(), 0);
  const Eigen::VectorXd tau = result.x;
  EXPECT_LE(tau.cwiseAbs().maxCoeff(), 200.0 + 1e-6);
  const Eigen::VectorXd Fc = f.elim.Ac_T() * tau + f.elim.Bc();
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector3d F = Fc.segment(3 * c, 3);
    const double limit = 0.6 / std::sqrt(2.0) * F.z();
    EXPECT_GE(F.z(), 5.0 - 1e-6) << c;
    EXPECT_LE(F.z(), 800.0 + 1e-6) << c;
    EXPECT_LE(std::abs(F.x()), limit + 1e-6) << c;
    EXPECT_LE(std::abs(F.y()), limit + 1e-6) << c;
  }
}

TEST(QpFormulation, AllocatesNothing) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "sanitizer build";
  Fixture f(51);
  const wbc::QpConstraints constraints(Settings(), 4);
  wbc::qp::QpProblem problem(constraints.dims());
  std::array<bool, 4> in_contact = {true, false, true, true};
  std::array<Eigen::Matrix3d, 4> R;
  for (auto& r : R) r.setIdentity();
  wbc::JointSpaceCost joint_cost(kNv);
  const double weights[3] = {1.0, 1.0, 1.0};
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(kNa);
  wbc::MatrixAA H;
  wbc::VectorA g;
  wbcd::test::NoAllocGuard guard;
  wbcd::test::SetEigenMallocAllowed(false);
  wbc::OperationalSpaceCost(f.maps.A_T(), f.maps.B(), f.xdd_ref, f.w, 1e-6, &H, &g);
  joint_cost.Compute(f.elim, f.maps, f.xdd_ref, f.rows, 3, weights, 1e-6, &H, &g);
  constraints.Fill(q, q, f.elim, in_contact, R, &problem);
  wbcd::test::SetEigenMallocAllowed(true);
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
