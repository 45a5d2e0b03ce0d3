// The dynamics of wbc against an independent implementation: Bullet's btMultiBody
// articulated-body algorithm (double precision, no damping, no contacts). Also tests the map
// between wbc's state conventions and Bullet's.

#include <gtest/gtest.h>

#include <random>

#include "sim_backend/multibody_builder.h"
#include "test/dynamics/dynamics_test_util.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/rnea.h"

namespace {

using wbcd::test::RandomState;
using wbcd::test::Towrisir;

// A small tree whose base CoM is off the base origin and whose inertias are not diagonal, so
// that the link-frame and base maps are not the identity.
const char* kSkewedUrdf = R"(<?xml version="1.0"?>
<robot name="skewed">
  <link name="base">
    <inertial><origin xyz="0.05 -0.03 0.02" rpy="0.3 -0.2 0.5"/><mass value="10"/>
      <inertia ixx="0.5" ixy="0.02" ixz="-0.01" iyy="0.7" iyz="0.03" izz="0.9"/></inertial>
  </link>
  <link name="l1">
    <inertial><origin xyz="0.1 0.02 -0.05" rpy="0.1 0.4 -0.3"/><mass value="2"/>
      <inertia ixx="0.02" ixy="0.001" ixz="0.002" iyy="0.03" iyz="-0.001" izz="0.025"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0 0.1 0.03" rpy="-0.5 0 0.2"/><mass value="1.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0.001" iyy="0.012" iyz="0" izz="0.015"/></inertial>
  </link>
  <link name="l3">
    <inertial><origin xyz="0.02 0 0.1" rpy="0 0 0"/><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0.2 0.1 0" rpy="0.2 0.1 -0.4"/><axis xyz="0.6 0.8 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 -0.1" rpy="-0.3 0.5 0"/><axis xyz="0 0 1"/>
    <limit effort="100" velocity="10"/></joint>
  <joint name="j3" type="prismatic"><parent link="base"/><child link="l3"/>
    <origin xyz="-0.2 0 0.1" rpy="0 0.3 0"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-1" upper="1" effort="100" velocity="10"/></joint>
</robot>)";

const wbc::Model& Skewed() {
  static const wbc::Model model = wbc::Model::FromUrdfString(kSkewedUrdf, "skewed.urdf", "");
  return model;
}

double RelativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / std::max(b.norm(), 1.0);
}

void CheckStateMapRoundTrip(const wbc::Model& model, std::uint32_t seed) {
  std::mt19937 rng(seed);
  wbcd::sim::MultiBodyBuilder builder(model);
  std::unique_ptr<btMultiBody> mb = builder.Build();
  wbc::Workspace ws(model);
  for (int trial = 0; trial < 20; ++trial) {
    const wbcd::test::State s = RandomState(model, &rng);
    builder.SetState(s.q, s.v, mb.get());
    Eigen::VectorXd q;
    Eigen::VectorXd v;
    builder.GetState(*mb, &q, &v);
    // The quaternion may come back negated (same rotation).
    if (q.segment<4>(3).dot(s.q.segment<4>(3)) < 0) q.segment<4>(3) *= -1.0;
    EXPECT_LT((q - s.q).norm(), 1e-12);
    EXPECT_LT((v - s.v).norm(), 1e-12);
    // Every Bullet link CoM sits where wbc's forward kinematics puts the body's CoM.
    wbc::ForwardKinematics(model, s.q, &ws);
    btAlignedObjectArray<btQuaternion> world_to_local;
    btAlignedObjectArray<btVector3> local_origin;
    mb->forwardKinematics(world_to_local, local_origin);
    for (int i = 1; i < model.num_bodies(); ++i) {
      const btVector3 p = mb->localPosToWorld(i - 1, btVector3(0, 0, 0));
      const Eigen::Vector3d p_WC =
          ws.X_WB[static_cast<std::size_t>(i)] * model.body(i).inertia.com();
      EXPECT_LT((Eigen::Vector3d(p.x(), p.y(), p.z()) - p_WC).norm(), 1e-12) << "body " << i;
    }
  }
}

TEST(BulletMap, StateRoundTripAndLinkPositionsTowrisir) { CheckStateMapRoundTrip(Towrisir(), 11); }

TEST(BulletMap, StateRoundTripAndLinkPositionsSkewedTree) { CheckStateMapRoundTrip(Skewed(), 12); }

TEST(BulletMap, LinkFramesAreCentresOfMassOnPrincipalAxes) {
  const wbc::Model& model = Skewed();
  wbcd::sim::MultiBodyBuilder builder(model);
  for (int i = 0; i < model.num_bodies(); ++i) {
    const wbcd::sim::BulletLinkFrame& f = builder.link_frame(i);
    const Eigen::Matrix3d& R = f.X_BL.rotation();
    EXPECT_LT((f.X_BL.translation() - model.body(i).inertia.com()).norm(), 1e-15);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    const Eigen::Matrix3d I_L = R.transpose() * model.body(i).inertia.inertia_com() * R;
    EXPECT_LT((I_L - Eigen::Matrix3d(f.principal_inertia.asDiagonal())).norm(), 1e-12);
  }
}

// Bullet's ABA qdd against inv(M) (tau - C - G) of this code, 100 random q, v, tau.
void CheckForwardDynamics(const wbc::Model& model, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> torque(-50.0, 50.0);
  wbcd::sim::BulletForwardDynamics bullet(model);
  wbc::Workspace ws(model);
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const wbcd::test::State s = RandomState(model, &rng);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.nv());
    for (int i = 6; i < model.nv(); ++i) tau(i) = torque(rng);
    const Eigen::VectorXd vd_bullet = bullet.Compute(s.q, s.v, tau, ws.gravity_W);
    const Eigen::VectorXd vd = wbc::ForwardDynamics(model, s.q, s.v, tau, &ws);
    const double err = RelativeError(vd, vd_bullet);
    worst = std::max(worst, err);
    EXPECT_LE(err, 1e-8) << "trial " << trial << "\nwbc    " << vd.transpose() << "\nbullet "
                         << vd_bullet.transpose();
  }
  testing::Test::RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("worst relative error vs Bullet: %.3e\n", worst);
}

TEST(BulletCrossCheck, ForwardDynamicsTowrisir100RandomStates) {
  CheckForwardDynamics(Towrisir(), 21);
}

TEST(BulletCrossCheck, ForwardDynamicsSkewedTree100RandomStates) {
  CheckForwardDynamics(Skewed(), 22);
}

}  // namespace
