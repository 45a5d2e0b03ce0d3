// The sparse factorization M = L' L and inv(M) from it (wbc/dynamics/mass_matrix_ltl.h) against
// the dense definitions, its pattern (no fill-in outside the ancestors), and its refusals.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>

#include "test/dynamics/dynamics_test_util.h"
#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/mass_matrix_ltl.h"

namespace {

using wbcd::test::RandomState;
using wbcd::test::Towrisir;

constexpr double kEps = std::numeric_limits<double>::epsilon();

bool IsAncestorOrSelf(const wbc::Workspace& ws, int j, int i) {
  for (int k = i; k >= 0; k = ws.v_parent[static_cast<std::size_t>(k)]) {
    if (k == j) return true;
  }
  return false;
}

TEST(MassMatrixLtl, CoordinateTreeHasParentsFirstAndTheBaseAsAChain) {
  const wbc::Model& model = Towrisir();
  wbc::Workspace ws(model);
  ASSERT_EQ(static_cast<int>(ws.v_parent.size()), model.nv());
  EXPECT_EQ(ws.v_parent[0], -1);
  for (int d = 1; d < 6; ++d) EXPECT_EQ(ws.v_parent[static_cast<std::size_t>(d)], d - 1);
  for (int d = 6; d < model.nv(); ++d) {
    EXPECT_GE(ws.v_parent[static_cast<std::size_t>(d)], 5) << "coordinate " << d;
    EXPECT_LT(ws.v_parent[static_cast<std::size_t>(d)], d) << "coordinate " << d;
  }
  // A joint hangs from its parent body's coordinate.
  const wbc::Body& wheel = model.body(model.FindBody("lf_wheel"));
  EXPECT_EQ(ws.v_parent[static_cast<std::size_t>(wheel.v_index)], model.body(wheel.parent).v_index);
}

TEST(MassMatrixLtl, FactorAndInverseMatchTheDenseOnes100RandomStates) {
  const wbc::Model& model = Towrisir();
  const int n = model.nv();
  wbc::Workspace ws(model);
  std::mt19937 rng(7);
  Eigen::MatrixXd L_inv(n, n);
  Eigen::MatrixXd M_inv(n, n);
  for (int trial = 0; trial < 100; ++trial) {
    const wbcd::test::State s = RandomState(model, &rng);
    const Eigen::MatrixXd M = wbc::Crba(model, s.q, &ws);
    ASSERT_TRUE(wbc::FactorizeMassMatrixLtl(&ws)) << "trial " << trial;
    const Eigen::MatrixXd L = ws.M_ltl.triangularView<Eigen::Lower>();
    // The pattern: L(i, j) = 0 exactly unless j is i or one of its ancestors.
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < i; ++j) {
        if (!IsAncestorOrSelf(ws, j, i)) {
          ASSERT_EQ(L(i, j), 0.0) << "trial " << trial << " (" << i << ", " << j << ")";
        }
      }
    }
    const double scale = M.lpNorm<Eigen::Infinity>();
    EXPECT_LE((L.transpose() * L - M).lpNorm<Eigen::Infinity>(), 100.0 * n * kEps * scale)
        << "trial " << trial;
    wbc::MassMatrixInverseLtl(ws, L_inv, M_inv);
    const Eigen::MatrixXd dense_inv = M.llt().solve(Eigen::MatrixXd::Identity(n, n));
    // Both inverses carry M's conditioning: an inverse's relative error is about cond(M) eps.
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues();
    const double cond = eig(n - 1) / eig(0);
    const double bound = 10.0 * n * kEps * cond;
    EXPECT_LE((M_inv - dense_inv).lpNorm<Eigen::Infinity>(),
              bound * dense_inv.lpNorm<Eigen::Infinity>())
        << "trial " << trial;
    EXPECT_EQ((M_inv - M_inv.transpose()).lpNorm<Eigen::Infinity>(), 0.0);
    EXPECT_LE((M * M_inv - Eigen::MatrixXd::Identity(n, n)).lpNorm<Eigen::Infinity>(), bound)
        << "trial " << trial;
  }
}

TEST(MassMatrixLtl, RefusesAMatrixThatIsNotPositiveDefinite) {
  const wbc::Model& model = Towrisir();
  wbc::Workspace ws(model);
  std::mt19937 rng(8);
  const wbcd::test::State s = RandomState(model, &rng);
  wbc::Crba(model, s.q, &ws);
  const Eigen::MatrixXd M = ws.M;
  ws.M(10, 10) = -1.0;
  EXPECT_FALSE(wbc::FactorizeMassMatrixLtl(&ws));
  ws.M = M;
  ws.M(3, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(wbc::FactorizeMassMatrixLtl(&ws));
  ws.M = M;
  // Positive diagonal, indefinite: a base coordinate coupled more than its inertia allows.
  ws.M(5, 4) = ws.M(4, 5) = 10.0 * std::sqrt(ws.M(4, 4) * ws.M(5, 5));
  EXPECT_FALSE(wbc::FactorizeMassMatrixLtl(&ws));
  ws.M = M;
  EXPECT_TRUE(wbc::FactorizeMassMatrixLtl(&ws));
}

}  // namespace
