// ExtrapolateReference: a reference sampled on a constant-acceleration trajectory and carried
// forward by its age equals the trajectory's own sample at that age.

#include "wbc/controller/reference_extrapolation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "test/support/no_alloc_guard.h"

namespace {

// The trajectory the planner samples: constant accelerations, a constant hand angular
// acceleration about a fixed axis, a constant base rate.
wbc::ControllerReference SampleAt(double t) {
  wbc::ControllerReference r;
  const Eigen::Vector3d p0(0.1, -0.2, 0.47), v0(1.0, 0.1, 0.0), a(0.5, -0.2, 0.05);
  r.p_WG = p0 + v0 * t + 0.5 * a * t * t;
  r.v_WG = v0 + a * t;
  r.a_WG = a;
  const Eigen::Vector4d q0(0.1, 0.2, -0.3, 0.4), qd0(10, 10.5, 9.5, 10), qdd(2, -1, 0.5, 3);
  r.q_wheel = q0 + qd0 * t + 0.5 * qdd * t * t;
  r.qd_wheel = qd0 + qdd * t;
  r.qdd_wheel = qdd;
  const Eigen::Vector3d e0(0.8, 0.1, 0.9), ev(0.3, 0.0, -0.2), ea(-1.0, 0.5, 0.2);
  r.p_WE = e0 + ev * t + 0.5 * ea * t * t;
  r.v_WE = ev + ea * t;
  r.a_WE = ea;
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, -0.5, 1.0).normalized();
  const double w0 = 0.7, dw = -2.0;
  const Eigen::Quaterniond E0(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
  r.R_WE = Eigen::Quaterniond(Eigen::AngleAxisd(w0 * t + 0.5 * dw * t * t, axis)) * E0;
  r.w_WE = (w0 + dw * t) * axis;
  r.dw_WE = dw * axis;
  const Eigen::Vector3d w_B(0.0, 0.05, 0.3);
  r.R_WB = Eigen::Quaterniond(Eigen::AngleAxisd(w_B.norm() * t, w_B.normalized()));
  r.w_WB_W = w_B;
  r.suspension_x_B = Eigen::Vector4d(0.3, 0.3, -0.3, -0.3);
  r.posture = Eigen::VectorXd::Constant(22, 0.25);
  return r;
}

TEST(ReferenceExtrapolation, CarriesASampleAlongItsOwnTrajectory) {
  for (const double age : {0.001, 0.005, 0.01, 0.05}) {
    wbc::ControllerReference r = SampleAt(0.0);
    wbc::ExtrapolateReference(age, &r);
    const wbc::ControllerReference want = SampleAt(age);
    EXPECT_LT((r.p_WG - want.p_WG).norm(), 1e-12) << age;
    EXPECT_LT((r.v_WG - want.v_WG).norm(), 1e-12) << age;
    EXPECT_LT((r.q_wheel - want.q_wheel).norm(), 1e-12) << age;
    EXPECT_LT((r.qd_wheel - want.qd_wheel).norm(), 1e-12) << age;
    EXPECT_LT((r.p_WE - want.p_WE).norm(), 1e-12) << age;
    EXPECT_LT((r.v_WE - want.v_WE).norm(), 1e-12) << age;
    EXPECT_LT(r.R_WE.angularDistance(want.R_WE), 1e-9) << age;
    EXPECT_LT((r.w_WE - want.w_WE).norm(), 1e-12) << age;
    EXPECT_LT(r.R_WB.angularDistance(want.R_WB), 1e-9) << age;
    // Positions without rates are kept.
    EXPECT_EQ(r.suspension_x_B, want.suspension_x_B);
    EXPECT_EQ(r.posture, want.posture);
  }
}

TEST(ReferenceExtrapolation, AZeroOrNegativeAgeChangesNothing) {
  for (const double age : {0.0, -0.01}) {
    wbc::ControllerReference r = SampleAt(0.3);
    wbc::ExtrapolateReference(age, &r);
    const wbc::ControllerReference want = SampleAt(0.3);
    EXPECT_EQ(r.p_WG, want.p_WG);
    EXPECT_EQ(r.q_wheel, want.q_wheel);
    EXPECT_EQ(r.R_WE.coeffs(), want.R_WE.coeffs());
  }
}

TEST(ReferenceExtrapolation, AllocatesNothing) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "allocations cannot be counted";
  wbc::ControllerReference r = SampleAt(0.0);
  wbcd::test::NoAllocGuard guard;
  wbc::ExtrapolateReference(0.004, &r);
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
