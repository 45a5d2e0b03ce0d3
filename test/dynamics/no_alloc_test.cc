// No heap allocation in any algorithm once the workspace exists: a malloc-counting guard and
// Eigen's runtime malloc check (the tests are built with EIGEN_RUNTIME_NO_MALLOC).

#include <gtest/gtest.h>

#include <random>

#include "test/dynamics/dynamics_test_util.h"
#include "test/support/no_alloc_guard.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/configuration.h"
#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/energy.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/mass_matrix_ltl.h"
#include "wbc/dynamics/rnea.h"
#include "wbc/dynamics/tick_dynamics.h"
#include "wbc/dynamics/wheel_contact.h"

namespace {

TEST(DynamicsNoAlloc, EveryAlgorithmAfterTheWorkspaceExists) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "allocations cannot be counted";
  const wbc::Model& model = wbcd::test::Towrisir();
  wbc::Workspace ws(model);
  wbc::Centroidal cen(model);
  wbc::TickDynamics tick(model, wbc::TickDynamicsConfig{});
  std::mt19937 rng(51);
  const wbcd::test::State s = wbcd::test::RandomState(model, &rng);
  const Eigen::VectorXd vd = Eigen::VectorXd::Ones(model.nv());
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.nv());
  Eigen::VectorXd q_out(model.nq());
  Eigen::VectorXd v_out(model.nv());
  wbc::Matrix6Xd J(6, model.nv());
  Eigen::Matrix3Xd Jp(3, model.nv());
  const int wheel = model.FindBody("lf_wheel");
  Eigen::MatrixXd L_inv(model.nv(), model.nv());
  Eigen::MatrixXd M_inv(model.nv(), model.nv());
  double sink = 0.0;

  wbcd::test::NoAllocGuard guard;
  wbcd::test::SetEigenMallocAllowed(false);
  wbc::ForwardKinematics(model, s.q, &ws);
  wbc::ForwardKinematics(model, s.q, s.v, &ws);
  wbc::CrbaAtPlacements(model, &ws);
  sink += wbc::Crba(model, s.q, &ws)(0, 0);
  sink += wbc::FactorizeMassMatrix(&ws) ? 1.0 : 0.0;
  sink += wbc::FactorizeMassMatrixLtl(&ws) ? 1.0 : 0.0;
  wbc::MassMatrixInverseLtl(ws, L_inv, M_inv);
  sink += M_inv(0, 0);
  sink += wbc::Rnea(model, s.q, s.v, vd, &ws)(0);
  sink += wbc::NonlinearEffects(model, s.q, s.v, &ws)(0);
  sink += wbc::NonlinearEffectsAtKinematics(model, &ws)(0);
  sink += wbc::Gravity(model, s.q, &ws)(0);
  sink += wbc::GravityAtPlacements(model, &ws)(0);
  sink += wbc::ForwardDynamics(model, s.q, s.v, tau, &ws)(0);
  wbc::ForwardKinematics(model, s.q, s.v, &ws);
  wbc::CrbaAtPlacements(model, &ws);
  for (wbc::JacobianFrame f :
       {wbc::JacobianFrame::kWorld, wbc::JacobianFrame::kBody, wbc::JacobianFrame::kMixed}) {
    wbc::FrameJacobian(model, ws, wheel, wbc::RigidTransform(), f, J);
    sink += wbc::FrameJdotV(model, ws, wheel, wbc::RigidTransform(), f)(0);
  }
  wbc::PointJacobian(model, ws, wheel, Eigen::Vector3d(0.1, 0, 0), Jp);
  sink += wbc::PointJdotV(model, ws, wheel, Eigen::Vector3d(0.1, 0, 0))(0);
  wbc::WheelContactJacobian(model, ws, wheel, 0.1, Jp);
  sink += wbc::WheelContactJdotV(model, ws, wheel, 0.1)(0);
  wbc::ComputeCentroidal(model, ws, wbc::BodySubset::kQuadruped, &cen);
  wbc::ComputeCentroidal(model, ws, wbc::BodySubset::kWholeRobot, &cen);
  sink += wbc::KineticEnergy(model, ws) + wbc::PotentialEnergy(model, ws);
  wbc::Integrate(model, s.q, s.v, 0.01, q_out);
  wbc::Difference(model, s.q, q_out, v_out);
  sink += tick.Update(s.q, s.v) ? 1.0 : 0.0;
  wbcd::test::SetEigenMallocAllowed(true);
  EXPECT_EQ(guard.count(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
