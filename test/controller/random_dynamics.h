#pragma once
// Random but well-conditioned dynamics terms of a floating-base robot's size, for the linear
// algebra of the controller: M symmetric positive definite, h, contact and task Jacobians.

#include <Eigen/Cholesky>
#include <random>

#include "wbc/controller/fixed_size.h"

namespace wbcd::test {

struct RandomDynamics {
  using MatrixN = wbc::BoundedMatrix<wbc::kMaxDof, wbc::kMaxDof>;
  using VectorN = wbc::BoundedVector<wbc::kMaxDof>;
  MatrixN M;
  MatrixN M_inv;
  VectorN h;
  wbc::BoundedMatrix<wbc::kMaxContactRows, wbc::kMaxDof> Jc;
  wbc::BoundedVector<wbc::kMaxContactRows> Jcd_qd;
};

inline Eigen::MatrixXd RandomMatrix(int rows, int cols, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd A(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) A(i, j) = u(*rng);
  }
  return A;
}

inline RandomDynamics MakeRandomDynamics(int nv, int contact_rows, std::mt19937* rng) {
  RandomDynamics d;
  const Eigen::MatrixXd R = RandomMatrix(nv, nv, rng);
  const Eigen::MatrixXd M = R * R.transpose() + nv * Eigen::MatrixXd::Identity(nv, nv);
  d.M = M;
  d.M_inv = M.llt().solve(Eigen::MatrixXd::Identity(nv, nv));
  d.h = RandomMatrix(nv, 1, rng) * 50.0;
  d.Jc = RandomMatrix(contact_rows, nv, rng);
  d.Jcd_qd = RandomMatrix(contact_rows, 1, rng);
  return d;
}

}  // namespace wbcd::test
