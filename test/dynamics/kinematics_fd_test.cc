// Every Jacobian against the finite-difference derivative of its position and orientation,
// every Jd*v against d/dt (J(q(t)) v) along q(t) = q (+) v t, the wheel contact Jacobian with
// the contact point re-evaluated at each sample, and JG against the CoM's motion. Error bounds
// come from the step size (dynamics_test_util.h, CentralDifference).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "test/dynamics/dynamics_test_util.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/configuration.h"
#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/wheel_contact.h"

namespace {

using wbcd::test::CentralDifference;
using wbcd::test::FiniteDifference;
using wbcd::test::RandomState;
using wbcd::test::Towrisir;

constexpr double kStep = 1e-4;
constexpr double kWheelRadius = 0.1;

Eigen::Vector3d RotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::VectorXd Moved(const wbc::Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                      double t) {
  Eigen::VectorXd out(model.nq());
  wbc::Integrate(model, q, v, t, out);
  return out;
}

struct FrameCase {
  int body;
  wbc::RigidTransform X_BF;
  const char* name;
};

std::vector<FrameCase> Frames(const wbc::Model& model) {
  const wbc::Frame& ee = model.frames()[static_cast<std::size_t>(model.FindFrame("arm_ee"))];
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  return {{ee.body, ee.X_BF, "arm_ee"},
          {model.FindBody("rh_lower_leg"), wbc::RigidTransform(R, {0.03, -0.02, -0.1}), "rh_leg"},
          {0, wbc::RigidTransform(R.transpose(), {0.2, 0.1, -0.05}), "base"},
          {model.FindBody("lf_wheel"), wbc::RigidTransform(), "lf_wheel"}};
}

void ExpectWithin(const Eigen::VectorXd& analytic, const FiniteDifference& fd,
                  const std::string& what) {
  const double err = (analytic - fd.derivative).lpNorm<Eigen::Infinity>();
  EXPECT_LE(err, fd.bound) << what << "\nanalytic " << analytic.transpose() << "\nfd       "
                           << fd.derivative.transpose();
  // The bound must be meaningful: far below the size of the quantity checked.
  EXPECT_LE(fd.bound, 1e-5 * std::max(1.0, analytic.lpNorm<Eigen::Infinity>())) << what;
}

TEST(JacobianFd, FrameJacobiansInAllThreeFrames) {
  const wbc::Model& model = Towrisir();
  wbc::Workspace ws(model);
  wbc::Workspace ws_fd(model);
  std::mt19937 rng(31);
  wbc::Matrix6Xd J_world(6, model.nv());
  wbc::Matrix6Xd J_body(6, model.nv());
  wbc::Matrix6Xd J_mixed(6, model.nv());
  for (int trial = 0; trial < 5; ++trial) {
    const wbcd::test::State s = RandomState(model, &rng);
    wbc::ForwardKinematics(model, s.q, s.v, &ws);
    for (const FrameCase& fc : Frames(model)) {
      wbc::FrameJacobian(model, ws, fc.body, fc.X_BF, wbc::JacobianFrame::kWorld, J_world);
      wbc::FrameJacobian(model, ws, fc.body, fc.X_BF, wbc::JacobianFrame::kBody, J_body);
      wbc::FrameJacobian(model, ws, fc.body, fc.X_BF, wbc::JacobianFrame::kMixed, J_mixed);
      const wbc::RigidTransform X_WF0 = ws.X_WB[static_cast<std::size_t>(fc.body)] * fc.X_BF;
      const Eigen::Matrix3d& R0 = X_WF0.rotation();
      const Eigen::Vector3d& p0 = X_WF0.translation();
      for (int k = 0; k < model.nv(); ++k) {
        const Eigen::VectorXd e = Eigen::VectorXd::Unit(model.nv(), k);
        // [w_W; p_dot]: the rotation vector of R(t) R0' and the origin position.
        const FiniteDifference fd = CentralDifference(
            [&](double t) {
              wbc::ForwardKinematics(model, Moved(model, s.q, e, t), &ws_fd);
              const wbc::RigidTransform X = ws_fd.X_WB[static_cast<std::size_t>(fc.body)] * fc.X_BF;
              Eigen::VectorXd out(6);
              out << RotationVector(X.rotation() * R0.transpose()), X.translation();
              return out;
            },
            kStep);
        const Eigen::Vector3d w = fd.derivative.head<3>();
        const Eigen::Vector3d pd = fd.derivative.tail<3>();
        const std::string what = std::string(fc.name) + " column " + std::to_string(k);
        ExpectWithin(J_mixed.col(k), fd, what + " mixed");
        FiniteDifference body = fd;
        body.derivative << R0.transpose() * w, R0.transpose() * pd;
        ExpectWithin(J_body.col(k), body, what + " body");
        FiniteDifference world = fd;
        world.derivative << w, pd - w.cross(p0);
        // |p0| < 3 m multiplies the angular error into the linear part.
        world.bound *= 4.0;
        ExpectWithin(J_world.col(k), world, what + " world");
      }
    }
  }
}

TEST(JacobianFd, JdotVInAllThreeFramesAndPoints) {
  const wbc::Model& model = Towrisir();
  wbc::Workspace ws(model);
  wbc::Workspace ws_fd(model);
  std::mt19937 rng(32);
  wbc::Matrix6Xd J(6, model.nv());
  Eigen::Matrix3Xd Jp(3, model.nv());
  for (int trial = 0; trial < 10; ++trial) {
    const wbcd::test::State s = RandomState(model, &rng);
    wbc::ForwardKinematics(model, s.q, s.v, &ws);
    for (const FrameCase& fc : Frames(model)) {
      for (wbc::JacobianFrame frame :
           {wbc::JacobianFrame::kWorld, wbc::JacobianFrame::kBody, wbc::JacobianFrame::kMixed}) {
        const FiniteDifference fd = CentralDifference(
            [&](double t) {
              wbc::ForwardKinematics(model, Moved(model, s.q, s.v, t), &ws_fd);
              wbc::FrameJacobian(model, ws_fd, fc.body, fc.X_BF, frame, J);
              return Eigen::VectorXd(J * s.v);
            },
            kStep);
        ExpectWithin(wbc::FrameJdotV(model, ws, fc.body, fc.X_BF, frame), fd,
                     std::string(fc.name) + " frame " + std::to_string(static_cast<int>(frame)));
      }
      const Eigen::Vector3d p_BQ = fc.X_BF.translation() + Eigen::Vector3d(0.01, 0.02, -0.03);
      const FiniteDifference fd = CentralDifference(
          [&](double t) {
            wbc::ForwardKinematics(model, Moved(model, s.q, s.v, t), &ws_fd);
            wbc::PointJacobian(model, ws_fd, fc.body, p_BQ, Jp);
            return Eigen::VectorXd(Jp * s.v);
          },
          kStep);
      ExpectWithin(wbc::PointJdotV(model, ws, fc.body, p_BQ), fd, std::string(fc.name) + " point");
      // The point Jacobian is the derivative of the point's position.
      wbc::PointJacobian(model, ws, fc.body, p_BQ, Jp);
      const FiniteDifference fd_p = CentralDifference(
          [&](double t) {
            wbc::ForwardKinematics(model, Moved(model, s.q, s.v, t), &ws_fd);
            return Eigen::VectorXd(ws_fd.X_WB[static_cast<std::size_t>(fc.body)] * p_BQ);
          },
          kStep);
      ExpectWithin(Jp * s.v, fd_p, std::string(fc.name) + " point velocity");
    }
  }
}

TEST(WheelContactFd, JacobianIsTheMaterialPointAndJdotVMovesTheContactPoint) {
  const wbc::Model& model = Towrisir();
  wbc::Workspace ws(model);
  wbc::Workspace ws_fd(model);
  std::mt19937 rng(33);
  Eigen::Matrix3Xd Jc(3, model.nv());
  Eigen::Matrix3Xd Jp(3, model.nv());
  for (int trial = 0; trial < 10; ++trial) {
    wbcd::test::State s = RandomState(model, &rng);
    if (trial < 5) {  // upright base too: the paper's case, wheels close to upright
      s.q.segment<4>(3) << 0.0, 0.0, 0.0, 1.0;
    }
    wbc::ForwardKinematics(model, s.q, s.v, &ws);
    for (const char* name : {"lf_wheel", "rf_wheel", "lh_wheel", "rh_wheel"}) {
      const int wheel = model.FindBody(name);
      wbc::WheelContactJacobian(model, ws, wheel, kWheelRadius, Jc);
      // Jc is the Jacobian of the material point at the contact point.
      const Eigen::Vector3d p_WP = wbc::WheelContactPoint(model, ws, wheel, kWheelRadius);
      const Eigen::Vector3d p_BP = ws.X_WB[static_cast<std::size_t>(wheel)].inverse() * p_WP;
      wbc::PointJacobian(model, ws, wheel, p_BP, Jp);
      EXPECT_LE((Jc - Jp).lpNorm<Eigen::Infinity>(), 1e-14) << name;
      // The contact point is the lowest point of the rim: its height is a minimum over the rim.
      const Eigen::Vector3d a_W =
          ws.X_WB[static_cast<std::size_t>(wheel)].rotation() * model.body(wheel).axis_B;
      const Eigen::Vector3d d = p_WP - ws.X_WB[static_cast<std::size_t>(wheel)].translation();
      EXPECT_NEAR(d.norm(), kWheelRadius, 1e-15);
      EXPECT_NEAR(d.dot(a_W), 0.0, 1e-15);
      EXPECT_NEAR(a_W.cross(d).z(), 0.0, 1e-15);  // d/dphi of the rim height vanishes
      // Jcd v against d/dt (Jc(q(t)) v), Jc re-evaluated at the moving contact point.
      const FiniteDifference fd = CentralDifference(
          [&](double t) {
            wbc::ForwardKinematics(model, Moved(model, s.q, s.v, t), &ws_fd);
            wbc::WheelContactJacobian(model, ws_fd, wheel, kWheelRadius, Jc);
            return Eigen::VectorXd(Jc * s.v);
          },
          kStep);
      ExpectWithin(wbc::WheelContactJdotV(model, ws, wheel, kWheelRadius), fd, name);
    }
  }
}

TEST(CentroidalFd, ComJacobianJGAndJGdotV) {
  const wbc::Model& model = Towrisir();
  wbc::Workspace ws(model);
  wbc::Workspace ws_fd(model);
  wbc::Centroidal cen(model);
  wbc::Centroidal cen_fd(model);
  std::mt19937 rng(34);
  for (int trial = 0; trial < 5; ++trial) {
    const wbcd::test::State s = RandomState(model, &rng);
    for (wbc::BodySubset subset : {wbc::BodySubset::kQuadruped, wbc::BodySubset::kWholeRobot}) {
      wbc::ForwardKinematics(model, s.q, s.v, &ws);
      wbc::CrbaAtPlacements(model, &ws);
      wbc::ComputeCentroidal(model, ws, subset, &cen);
      const std::string what = subset == wbc::BodySubset::kQuadruped ? "quadruped" : "whole";
      EXPECT_NEAR(
          cen.mass,
          subset == wbc::BodySubset::kQuadruped ? model.quadruped_mass() : model.total_mass(),
          1e-12);
      EXPECT_LE((cen.p_WG - wbc::CenterOfMassAtPlacements(model, ws, subset)).norm(), 1e-14);
      // JG's linear rows are the CoM velocity in base axes; J_com_W in world.
      const Eigen::Matrix3d& R0 = ws.X_WB[0].rotation();
      EXPECT_LE((R0 * cen.J_G.bottomRows<3>() - cen.J_com_W).lpNorm<Eigen::Infinity>(), 1e-12);
      for (int k = 0; k < model.nv(); ++k) {
        const Eigen::VectorXd e = Eigen::VectorXd::Unit(model.nv(), k);
        const FiniteDifference fd = CentralDifference(
            [&](double t) {
              return Eigen::VectorXd(
                  wbc::ComputeCenterOfMass(model, Moved(model, s.q, e, t), subset, &ws_fd));
            },
            kStep);
        ExpectWithin(cen.J_com_W.col(k), fd, what + " com column " + std::to_string(k));
      }
      // The CoM velocity, and hG = IG JG v computed from Mquad equals the momentum summed over
      // the bodies (an independent computation).
      EXPECT_LE((cen.J_com_W * s.v - cen.v_WG).norm(), 1e-12);
      const Eigen::VectorXd h = cen.I_G * cen.J_G * s.v;
      EXPECT_LE((h - cen.h_G).lpNorm<Eigen::Infinity>(), 1e-10 * std::max(1.0, h.norm())) << what;
      // JGd v against d/dt (JG(q(t)) v).
      const FiniteDifference fd = CentralDifference(
          [&](double t) {
            wbc::ForwardKinematics(model, Moved(model, s.q, s.v, t), s.v, &ws_fd);
            wbc::CrbaAtPlacements(model, &ws_fd);
            wbc::ComputeCentroidal(model, ws_fd, subset, &cen_fd);
            return Eigen::VectorXd(cen_fd.J_G * s.v);
          },
          kStep);
      ExpectWithin(cen.JGdot_v, fd, what + " JGdot_v");
      // CoM acceleration at vd = 0.
      const FiniteDifference fd_a = CentralDifference(
          [&](double t) {
            wbc::ForwardKinematics(model, Moved(model, s.q, s.v, t), s.v, &ws_fd);
            wbc::CrbaAtPlacements(model, &ws_fd);
            wbc::ComputeCentroidal(model, ws_fd, subset, &cen_fd);
            return Eigen::VectorXd(cen_fd.v_WG);
          },
          kStep);
      ExpectWithin(cen.a_WG_bias, fd_a, what + " com acceleration");
    }
  }
}

TEST(Configuration, IntegrateAndDifferenceAreInverse) {
  const wbc::Model& model = Towrisir();
  std::mt19937 rng(35);
  Eigen::VectorXd q2(model.nq());
  Eigen::VectorXd q3(model.nq());
  Eigen::VectorXd v(model.nv());
  for (int trial = 0; trial < 50; ++trial) {
    const wbcd::test::State s = RandomState(model, &rng);
    wbc::Integrate(model, s.q, s.v, 0.7, q2);
    wbc::Difference(model, s.q, q2, v);
    EXPECT_LE((v - 0.7 * s.v).norm(), 1e-12);
    // Constant body twist: two half steps equal one step (a one-parameter subgroup).
    wbc::Integrate(model, s.q, s.v, 0.35, q3);
    wbc::Integrate(model, q3, s.v, 0.35, q3);
    Eigen::VectorXd dq = q3 - q2;
    if (q3.segment<4>(3).dot(q2.segment<4>(3)) < 0)
      dq.segment<4>(3) = q3.segment<4>(3) + q2.segment<4>(3);
    EXPECT_LE(dq.norm(), 1e-12);
  }
}

}  // namespace
