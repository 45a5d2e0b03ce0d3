// Eq. (9)-(11): the maps must satisfy the constrained dynamics (2) and the rolling
// constraint (6) for any torque, with or without known generalized forces (eq. 28).

#include "wbc/controller/contact_elimination.h"

#include <gtest/gtest.h>

#include "test/controller/random_dynamics.h"
#include "test/support/no_alloc_guard.h"

namespace {

constexpr int kNv = 28;
constexpr int kNa = 22;

Eigen::VectorXd ApplyS_T(const Eigen::VectorXd& tau) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(kNv);
  f.tail(kNa) = tau;
  return f;
}

TEST(ContactElimination, SatisfiesDynamicsAndRollingConstraint) {
  std::mt19937 rng(7);
  for (int contacts = 0; contacts <= 4; ++contacts) {
    const auto d = wbcd::test::MakeRandomDynamics(kNv, 3 * contacts, &rng);
    wbc::ContactElimination elim(kNv);
    ASSERT_TRUE(elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd));
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd tau = wbcd::test::RandomMatrix(kNa, 1, &rng) * 100.0;
      const Eigen::VectorXd qdd = elim.Aq_T() * tau + elim.Bq();
      const Eigen::VectorXd Fc = elim.Ac_T() * tau + elim.Bc();
      // (2): M qdd + h = Jc' Fc + S' tau
      const Eigen::VectorXd residual = d.M * qdd + d.h - d.Jc.transpose() * Fc - ApplyS_T(tau);
      EXPECT_LT(residual.norm(), 1e-9 * (1.0 + (d.M * qdd).norm())) << contacts << " contacts";
      // (6): Jc qdd + Jcd qd = 0
      if (contacts > 0) {
        EXPECT_LT((d.Jc * qdd + d.Jcd_qd).norm(), 1e-9) << contacts << " contacts";
      }
    }
  }
}

TEST(ContactElimination, KnownGeneralizedForcesEnterAsMinusH) {
  // Eq. (28): an impedance torque tau_im on the right-hand side of (2). Passing h - tau_im must
  // give the force and acceleration of M qdd + h = Jc' Fc + S' tau + tau_im.
  std::mt19937 rng(11);
  const auto d = wbcd::test::MakeRandomDynamics(kNv, 12, &rng);
  const Eigen::VectorXd tau_im = ApplyS_T(wbcd::test::RandomMatrix(kNa, 1, &rng) * 30.0);
  wbc::ContactElimination::VectorN h_eff = d.h - tau_im;
  wbc::ContactElimination elim(kNv);
  ASSERT_TRUE(elim.Compute(d.M_inv, h_eff, d.Jc, d.Jcd_qd));
  const Eigen::VectorXd tau = wbcd::test::RandomMatrix(kNa, 1, &rng) * 100.0;
  const Eigen::VectorXd qdd = elim.Aq_T() * tau + elim.Bq();
  const Eigen::VectorXd Fc = elim.Ac_T() * tau + elim.Bc();
  const Eigen::VectorXd residual = d.M * qdd + d.h - d.Jc.transpose() * Fc - ApplyS_T(tau) - tau_im;
  EXPECT_LT(residual.norm(), 1e-8);
  EXPECT_LT((d.Jc * qdd + d.Jcd_qd).norm(), 1e-9);
}

TEST(ContactElimination, DependentContactsAreReported) {
  std::mt19937 rng(3);
  auto d = wbcd::test::MakeRandomDynamics(kNv, 6, &rng);
  d.Jc.row(5) = d.Jc.row(0);  // two rows constrain the same direction
  wbc::ContactElimination elim(kNv);
  EXPECT_FALSE(elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd));
}

TEST(ContactElimination, AllocatesNothing) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "sanitizer build";
  std::mt19937 rng(5);
  const auto d = wbcd::test::MakeRandomDynamics(kNv, 12, &rng);
  wbc::ContactElimination elim(kNv);
  wbcd::test::NoAllocGuard guard;
  wbcd::test::SetEigenMallocAllowed(false);
  for (int i = 0; i < 10; ++i) elim.Compute(d.M_inv, d.h, d.Jc, d.Jcd_qd);
  wbcd::test::SetEigenMallocAllowed(true);
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
