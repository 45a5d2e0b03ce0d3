// CRBA against RNEA column by column, the properties of M and Mquad, and the RNEA variants
// against each other.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <limits>
#include <random>

#include "test/dynamics/dynamics_test_util.h"
#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/rnea.h"

namespace {

using wbcd::test::RandomState;
using wbcd::test::Towrisir;

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Both algorithms are exact in exact arithmetic; each entry is a sum of at most ~nb products
// of terms of the size of M and G. The rounding bound used is 1000 eps (|M|max + |G|max): a
// few hundred flops deep, each contributing at most eps relative.
double RoundingBound(const Eigen::MatrixXd& M, const Eigen::VectorXd& G) {
  return 1000.0 * kEps * (M.lpNorm<Eigen::Infinity>() + G.lpNorm<Eigen::Infinity>());
}

TEST(Crba, MatchesRneaColumnByColumn100RandomStates) {
  const wbc::Model& model = Towrisir();
  wbc::Workspace ws(model);
  std::mt19937 rng(1);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv());
  for (int trial = 0; trial < 100; ++trial) {
    const wbcd::test::State s = RandomState(model, &rng);
    const Eigen::MatrixXd M = wbc::Crba(model, s.q, &ws);
    const Eigen::VectorXd G = wbc::Rnea(model, s.q, zero, zero, &ws);
    const double tol = RoundingBound(M, G);
    for (int i = 0; i < model.nv(); ++i) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(model.nv(), i);
      const Eigen::VectorXd col = wbc::Rnea(model, s.q, zero, e, &ws) - G;
      ASSERT_LE((M.col(i) - col).lpNorm<Eigen::Infinity>(), tol)
          << "trial " << trial << " column " << i;
    }
  }
}

TEST(Crba, MassMatrixIsSymmetricPositiveDefinite) {
  const wbc::Model& model = Towrisir();
  wbc::Workspace ws(model);
  std::mt19937 rng(2);
  for (int trial = 0; trial < 100; ++trial) {
    const wbcd::test::State s = RandomState(model, &rng);
    const Eigen::MatrixXd M = wbc::Crba(model, s.q, &ws);
    EXPECT_EQ((M - M.transpose()).lpNorm<Eigen::Infinity>(), 0.0);
    const double min_eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues()(0);
    EXPECT_GT(min_eig, 0.0) << "trial " << trial;
    EXPECT_TRUE(wbc::FactorizeMassMatrix(&ws));
    // The base block is the whole robot's composite inertia: its mass is the total mass.
    EXPECT_NEAR(M(3, 3), model.total_mass(), 1e-12 * model.total_mass());
  }
}

TEST(Crba, MquadIsZeroInArmRowsAndColumns) {
  const wbc::Model& model = Towrisir();
  wbc::Workspace ws(model);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const wbcd::test::State s = RandomState(model, &rng);
    wbc::Crba(model, s.q, &ws);
    for (int b : model.arm_bodies()) {
      const int vi = model.body(b).v_index;
      EXPECT_EQ(ws.M_quad.row(vi).lpNorm<Eigen::Infinity>(), 0.0);
      EXPECT_EQ(ws.M_quad.col(vi).lpNorm<Eigen::Infinity>(), 0.0);
    }
    EXPECT_NEAR(ws.M_quad(3, 3), model.quadruped_mass(), 1e-12 * model.total_mass());
  }
}

// Eq. (4) by definition: Mquad = sum over the quadruped bodies of J_i' I_i J_i with the body
// Jacobians in body coordinates.
TEST(Crba, MquadEqualsSumOfBodyJacobianQuadraticForms) {
  const wbc::Model& model = Towrisir();
  wbc::Workspace ws(model);
  std::mt19937 rng(4);
  wbc::Matrix6Xd J(6, model.nv());
  for (int trial = 0; trial < 20; ++trial) {
    const wbcd::test::State s = RandomState(model, &rng);
    wbc::ForwardKinematics(model, s.q, s.v, &ws);
    wbc::CrbaAtPlacements(model, &ws);
    Eigen::MatrixXd Mq = Eigen::MatrixXd::Zero(model.nv(), model.nv());
    Eigen::MatrixXd Mall = Eigen::MatrixXd::Zero(model.nv(), model.nv());
    for (int i = 0; i < model.num_bodies(); ++i) {
      wbc::FrameJacobian(model, ws, i, wbc::RigidTransform(), wbc::JacobianFrame::kBody, J);
      const Eigen::MatrixXd term = J.transpose() * model.body(i).inertia.Matrix() * J;
      Mall += term;
      if (model.body(i).group == wbc::BodyGroup::kQuadruped) Mq += term;
    }
    const double tol = 1000.0 * kEps * ws.M.lpNorm<Eigen::Infinity>();
    EXPECT_LE((Mq - ws.M_quad).lpNorm<Eigen::Infinity>(), tol) << "trial " << trial;
    EXPECT_LE((Mall - ws.M).lpNorm<Eigen::Infinity>(), tol) << "trial " << trial;
  }
}

TEST(Rnea, VariantsAgree) {
  const wbc::Model& model = Towrisir();
  wbc::Workspace ws(model);
  std::mt19937 rng(5);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv());
  for (int trial = 0; trial < 50; ++trial) {
    const wbcd::test::State s = RandomState(model, &rng);
    const Eigen::VectorXd nle_rnea = wbc::Rnea(model, s.q, s.v, zero, &ws);
    const Eigen::VectorXd g_rnea = wbc::Rnea(model, s.q, zero, zero, &ws);
    const Eigen::VectorXd nle = wbc::NonlinearEffects(model, s.q, s.v, &ws);
    const Eigen::VectorXd g = wbc::Gravity(model, s.q, &ws);
    const double tol = 1000.0 * kEps * std::max(1.0, nle_rnea.lpNorm<Eigen::Infinity>());
    EXPECT_LE((nle - nle_rnea).lpNorm<Eigen::Infinity>(), tol);
    EXPECT_LE((g - g_rnea).lpNorm<Eigen::Infinity>(), tol);
    // The base force of G holds the robot's weight: -m R_WB' g_W.
    const Eigen::Vector3d weight =
        -model.total_mass() * (ws.X_WB[0].rotation().transpose() * ws.gravity_W);
    EXPECT_LE((g.segment<3>(3) - weight).norm(), tol);
  }
}

TEST(Rnea, ForwardDynamicsInvertsInverseDynamics) {
  const wbc::Model& model = Towrisir();
  wbc::Workspace ws(model);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> torque(-50.0, 50.0);
  for (int trial = 0; trial < 50; ++trial) {
    const wbcd::test::State s = RandomState(model, &rng);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.nv());
    for (int i = 6; i < model.nv(); ++i) tau(i) = torque(rng);
    const Eigen::VectorXd vd = wbc::ForwardDynamics(model, s.q, s.v, tau, &ws);
    const Eigen::VectorXd tau_back = wbc::Rnea(model, s.q, s.v, vd, &ws);
    // Cholesky backward error ~ n eps cond(M): the residual is bounded relative to |M| |vd|.
    const double tol = 1e4 * kEps *
                       (ws.M.lpNorm<Eigen::Infinity>() * vd.lpNorm<Eigen::Infinity>() +
                        tau.lpNorm<Eigen::Infinity>() + ws.nle.lpNorm<Eigen::Infinity>());
    EXPECT_LE((tau_back - tau).lpNorm<Eigen::Infinity>(), tol) << "trial " << trial;
  }
}

}  // namespace
