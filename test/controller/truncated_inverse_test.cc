// Eq. (20)'s truncation (wbc/controller/truncated_inverse.h): the projector path
// (ComputeProjector, a pivoted Cholesky factor and the eigen-decomposition of its Gram matrix)
// against the full eigen-decomposition (Compute) on positive semi-definite matrices of every
// rank, eigenvalues on both sides of the floor, and the two scales.

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <random>

#include "wbc/controller/truncated_inverse.h"

namespace {

using Matrix = wbc::TruncatedInverse::Matrix;

// U diag(sigma) U' with U a random orthogonal m x m matrix.
Matrix RandomPsd(const Eigen::VectorXd& sigma, std::mt19937* rng) {
  const Eigen::Index m = sigma.size();
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd G(m, m);
  for (Eigen::Index i = 0; i < G.size(); ++i) G.data()[i] = normal(*rng);
  const Eigen::MatrixXd U = Eigen::HouseholderQR<Eigen::MatrixXd>(G).householderQ();
  Eigen::MatrixXd A = U * sigma.asDiagonal() * U.transpose();
  A = 0.5 * (A + A.transpose());
  return A;
}

struct Case {
  const char* name;
  Eigen::VectorXd sigma;
  double threshold;
  double scale;
  int rank;
};

std::vector<Case> Cases() {
  std::vector<Case> cases;
  Eigen::VectorXd full(6);
  full << 3.0, 1.0, 0.5, 0.2, 1e-2, 1e-3;
  cases.push_back({"full rank 6", full, 1e-6, 0.0, 6});
  Eigen::VectorXd posture = Eigen::VectorXd::Zero(22);
  posture.head(3) << 2.0, 0.3, 4e-3;
  cases.push_back({"rank 3 of 22 (a projected posture task)", posture, 1e-6, 30.0, 3});
  Eigen::VectorXd straddle(8);
  straddle << 1.0, 0.5, 2e-6, 5e-7, 1e-9, 0.0, 0.0, 0.0;
  // Floor 1e-6 x 1: 2e-6 kept, 5e-7 and below truncated although the factor finds them.
  cases.push_back({"eigenvalues on both sides of the floor", straddle, 1e-6, 1.0, 3});
  cases.push_back({"the same, floor relative to the largest", straddle, 1e-6, 0.0, 3});
  Eigen::VectorXd tiny = Eigen::VectorXd::Zero(5);
  tiny(0) = 1e-20;
  cases.push_back({"nothing above the floor", tiny, 1e-6, 1.0, 0});
  cases.push_back({"zero matrix", Eigen::VectorXd::Zero(4), 1e-6, 1.0, 0});
  return cases;
}

TEST(TruncatedInverse, ProjectorPathMatchesTheEigenDecomposition) {
  std::mt19937 rng(3);
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    for (int trial = 0; trial < 20; ++trial) {
      const Matrix A = RandomPsd(c.sigma, &rng);
      wbc::TruncatedInverse full;
      wbc::TruncatedInverse proj;
      const int r_full = full.Compute(A, c.threshold, c.scale);
      const int r = proj.ComputeProjector(A, c.threshold, c.scale);
      ASSERT_EQ(r_full, c.rank);
      ASSERT_EQ(r, c.rank);
      const Eigen::Index m = A.rows();
      ASSERT_EQ(proj.projector().rows(), m);
      ASSERT_EQ(proj.root().rows(), m);
      ASSERT_EQ(proj.root().cols(), r);
      if (r == 0) {
        EXPECT_EQ(proj.projector().norm(), 0.0);
        continue;
      }
      const Eigen::MatrixXd P_full = full.L_pinv() * full.L();
      const double tol = 1e-9;
      EXPECT_LE((proj.projector() - P_full).norm(), tol);
      // P is an orthogonal projector of rank r, and K K' = L.
      const Eigen::MatrixXd P = proj.projector();
      EXPECT_LE((P * P - P).norm(), tol);
      EXPECT_NEAR(P.trace(), r, tol);
      const Eigen::MatrixXd KKt = proj.root() * proj.root().transpose();
      EXPECT_LE((KKt - full.L()).norm(), tol * full.L().norm());
    }
  }
}

TEST(TruncatedInverse, ProjectorPathRefusesNonFiniteInput) {
  Matrix A = Matrix::Identity(4, 4);
  A(1, 2) = std::numeric_limits<double>::quiet_NaN();
  wbc::TruncatedInverse t;
  EXPECT_EQ(t.ComputeProjector(A, 1e-6, 1.0), 0);
  EXPECT_EQ(t.projector().norm(), 0.0);
  EXPECT_EQ(t.root().cols(), 0);
}

}  // namespace
