// wbc::MotionGenerator (the paper's section 3.4) on the TowrISIR model: driving straight gives
// the rolling wheel rates v / r; motions that roll are recovered exactly at the velocity and the
// acceleration level (eq. 7a/7b, eq. 5 and its derivative), checked against constraint matrices
// built here independently; turning is skid steering and sideways motion cannot roll, and both
// are reported through the residual; the update allocates nothing.

#include "wbc/controller/motion_generator.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <random>

#include "daemon/config/config.h"
#include "test/support/no_alloc_guard.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/standing_posture.h"
#include "wbc/dynamics/wheel_contact.h"
#include "wbc/errors.h"

namespace {

const std::string kConfig = std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml";
// Every quantity compared below is O(1..10) in SI units and comes out of a few dense products of
// size <= 28 and a 6 x 6 / 12 x 4 solve with condition numbers O(10): the rounding error is
// ~1e-13. 1e-9 leaves four orders of margin and still fails any modelling error (a wrong sign,
// frame or bias term shows at >= 1e-3).
constexpr double kTol = 1e-9;

struct Robot {
  wbcd::LoadedRobot loaded = wbcd::LoadConfigAndModel(kConfig);
  const wbc::Model& model = loaded.model;

  wbc::MotionGeneratorParams Params() const {
    wbc::MotionGeneratorParams params;
    params.wheel_radius_m = loaded.config.robot.wheel_radius_m;
    return params;
  }

  Eigen::VectorXd NominalQ() const {
    Eigen::VectorXd q = wbc::StandingConfiguration(model, loaded.config.robot.nominal_posture,
                                                   loaded.config.robot.wheel_radius_m);
    return q;
  }
};

// The constraint quantities at (q, v), built from the dynamics API without the generator.
struct Constraints {
  Eigen::MatrixXd Jc;     // 12 x nv, eq. (7a)
  Eigen::VectorXd Jcd_v;  // 12, eq. (7b)
  Eigen::MatrixXd J_com;  // 3 x nv, quadruped CoM, world
  Eigen::Vector3d a_com_bias;
  Eigen::MatrixXd J_ang;  // 3 x nv, base angular velocity, world axes
  Eigen::Vector3d ang_bias;
  Eigen::Vector3d p_G;                 // quadruped CoM [m]
  Eigen::Matrix<double, 3, 4> P;       // contact points [m]
  Eigen::Matrix<double, 3, 4> axis_W;  // wheel spin axes, world
};

Constraints Evaluate(const wbc::Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                     double radius) {
  const int n = model.nv();
  wbc::Workspace ws(model);
  wbc::ForwardKinematics(model, q, v, &ws);
  wbc::CrbaAtPlacements(model, &ws);
  wbc::Centroidal quad(model);
  wbc::ComputeCentroidal(model, ws, wbc::BodySubset::kQuadruped, &quad);
  Constraints c;
  c.Jc.resize(12, n);
  c.Jcd_v.resize(12);
  const char* wheels[4] = {"lf_wheel", "rf_wheel", "lh_wheel", "rh_wheel"};
  for (int k = 0; k < 4; ++k) {
    const int body = model.FindJoint(wheels[k]);
    Eigen::Matrix3Xd Jk(3, n);
    wbc::WheelContactJacobian(model, ws, body, radius, Jk);
    c.Jc.middleRows(3 * k, 3) = Jk;
    c.Jcd_v.segment<3>(3 * k) = wbc::WheelContactJdotV(model, ws, body, radius);
    c.P.col(k) = wbc::WheelContactPoint(model, ws, body, radius);
    c.axis_W.col(k) = ws.X_WB[static_cast<std::size_t>(body)].rotation() * model.body(body).axis_B;
  }
  c.J_com = quad.J_com_W;
  c.a_com_bias = quad.a_WG_bias;
  c.p_G = quad.p_WG;
  wbc::Matrix6Xd J(6, n);
  wbc::FrameJacobian(model, ws, 0, wbc::RigidTransform::Identity(), wbc::JacobianFrame::kMixed, J);
  c.J_ang = J.topRows<3>();
  c.ang_bias =
      wbc::FrameJdotV(model, ws, 0, wbc::RigidTransform::Identity(), wbc::JacobianFrame::kMixed)
          .head<3>();
  return c;
}

double MaxAbs(const Eigen::VectorXd& x) { return x.cwiseAbs().maxCoeff(); }

// Eigen's own allocation check, where the build enables it (EIGEN_RUNTIME_NO_MALLOC); the
// NoAllocGuard counts allocations in every build.
void AllowEigenMalloc(bool allowed) {
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(allowed);
#else
  static_cast<void>(allowed);
#endif
}

class MotionGeneratorTest : public ::testing::Test {
 protected:
  Robot robot_;
  const wbc::Model& model_ = robot_.model;
  const double r_ = robot_.loaded.config.robot.wheel_radius_m;
  wbc::MotionGenerator generator_{model_, robot_.Params()};
  wbc::MotionReference out_{model_};
};

TEST_F(MotionGeneratorTest, RejectsAModelWithoutTheWheelJoint) {
  wbc::MotionGeneratorParams params = robot_.Params();
  params.wheel_joints[2] = "no_such_wheel";
  EXPECT_THROW(wbc::MotionGenerator(model_, params), wbc::ConfigError);
  params = robot_.Params();
  params.wheel_radius_m = 0.0;
  EXPECT_THROW(wbc::MotionGenerator(model_, params), wbc::ConfigError);
}

// (a) Straight ahead at 1 m/s, accelerating at 0.5 m/s^2, legs still.
TEST_F(MotionGeneratorTest, DrivingStraightRollsTheWheelsAtVOverR) {
  const Eigen::VectorXd q = robot_.NominalQ();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(model_.nv());
  wbc::MotionRequest request;
  request.v_com_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  request.a_com_W = Eigen::Vector3d(0.5, 0.0, 0.0);
  ASSERT_EQ(generator_.Update(q, v, request, &out_), wbc::MotionStatus::kOk);
  EXPECT_EQ(out_.rank, 4);

  // The base translates forward at exactly the CoM velocity (legs still, wheel CoMs on their
  // axes: the quadruped moves rigidly) and does not turn.
  EXPECT_LT(out_.base_twist.head<3>().norm(), kTol);
  EXPECT_LT((out_.base_twist.tail<3>() - Eigen::Vector3d(1.0, 0.0, 0.0)).norm(), kTol);
  EXPECT_LT((out_.base_acceleration.tail<3>() - Eigen::Vector3d(0.5, 0.0, 0.0)).norm(), kTol);

  // The wheel rate's sign from the rolling constraint itself: the x row of wheel k reads
  // 1 m/s (base) + Jc(3k, wheel column) qd_k = 0.
  const Constraints c = Evaluate(model_, q, out_.v, r_);
  for (int k = 0; k < 4; ++k) {
    const int col = model_.body(generator_.wheel_bodies()[static_cast<std::size_t>(k)]).v_index;
    const double rolling_x = c.Jc(3 * k, col);  // contact x velocity per rad/s of spin
    EXPECT_NEAR(std::abs(rolling_x), r_, kTol) << "wheel " << k;
    EXPECT_NEAR(out_.qd_wheels(k), -1.0 / rolling_x, kTol) << "wheel " << k;
    // With the spin axis +y (URDF), (w y) x (-r z) = -w r x: forward rolling is +v / r.
    EXPECT_GT(c.axis_W(1, k), 0.99);
    EXPECT_NEAR(out_.qd_wheels(k), 1.0 / 0.1, kTol) << "wheel " << k;
    EXPECT_NEAR(out_.qdd_wheels(k), 0.5 / 0.1, kTol) << "wheel " << k;
  }
  EXPECT_LT(out_.velocity_residual, kTol);
  EXPECT_LT(out_.acceleration_residual, kTol);
  // Eq. (5): lG / m is the CoM velocity (G axes = base axes = world here).
  EXPECT_LT((out_.h_G.tail<3>() / model_.quadruped_mass() - request.v_com_W).norm(), kTol);
}

// (b) and (c): random configurations and random motions that do roll (v0 in the null space of
// Jc, vd0 solving eq. 7b) with moving legs and arm. The request is what v0 and vd0 produce; the
// generator must return exactly v0 and vd0 (the solution is unique: 6 hard rows fix the base,
// the 12 x 4 reduced rolling system has rank 4). The measured base twist and wheel rates passed
// in are garbage: the generator must not read them.
TEST_F(MotionGeneratorTest, RecoversRandomRollingMotionsWithMovingLegs) {
  std::mt19937 rng(20240605);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = model_.nv();
  for (int trial = 0; trial < 25; ++trial) {
    Eigen::VectorXd q = robot_.NominalQ();
    q.head<3>() += 0.5 * Eigen::Vector3d(u(rng), u(rng), 0.1 * u(rng));
    const Eigen::Quaterniond quat = Eigen::AngleAxisd(3.0 * u(rng), Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(0.2 * u(rng), Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(0.2 * u(rng), Eigen::Vector3d::UnitX());
    q.segment<4>(3) = quat.coeffs();  // x y z w
    for (int j = 0; j < model_.num_joints(); ++j) q(7 + j) += 0.3 * u(rng);

    Eigen::VectorXd v_rand(n);
    for (int i = 0; i < n; ++i) v_rand(i) = u(rng);
    Constraints c = Evaluate(model_, q, v_rand, r_);
    const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(c.Jc);
    const Eigen::VectorXd v0 = v_rand - cod.solve(c.Jc * v_rand);
    c = Evaluate(model_, q, v0, r_);
    ASSERT_LT(MaxAbs(c.Jc * v0), 1e-12);
    Eigen::VectorXd vd_rand(n);
    for (int i = 0; i < n; ++i) vd_rand(i) = u(rng);
    const Eigen::VectorXd vd0 = vd_rand - cod.solve(c.Jc * vd_rand + c.Jcd_v);
    ASSERT_LT(MaxAbs(c.Jc * vd0 + c.Jcd_v), 1e-12);

    wbc::MotionRequest request;
    request.v_com_W = c.J_com * v0;
    request.w_base_W = c.J_ang * v0;
    request.a_com_W = c.J_com * vd0 + c.a_com_bias;
    request.wd_base_W = c.J_ang * vd0 + c.ang_bias;
    Eigen::VectorXd v_measured = v0;
    v_measured.head<6>().setConstant(7.0);
    for (const int body : generator_.wheel_bodies()) v_measured(model_.body(body).v_index) = -3.0;

    ASSERT_EQ(generator_.Update(q, v_measured, vd0.tail(model_.num_joints()), request, &out_),
              wbc::MotionStatus::kOk)
        << "trial " << trial << " residuals " << out_.velocity_residual << " "
        << out_.acceleration_residual;
    EXPECT_LT(MaxAbs(out_.v - v0), kTol) << "trial " << trial;
    EXPECT_LT(MaxAbs(out_.vd - vd0), kTol) << "trial " << trial;

    // The same checks against the constraints directly, at the generated motion.
    const Constraints g = Evaluate(model_, q, out_.v, r_);
    EXPECT_LT(MaxAbs(g.Jc * out_.v), kTol) << "eq. (7a), trial " << trial;
    EXPECT_LT((g.J_com * out_.v - request.v_com_W).norm(), kTol) << "eq. (5), trial " << trial;
    EXPECT_LT((g.J_ang * out_.v - request.w_base_W).norm(), kTol) << "trial " << trial;
    EXPECT_LT(MaxAbs(g.Jc * out_.vd + g.Jcd_v), kTol) << "eq. (7b), trial " << trial;
    EXPECT_LT((g.J_com * out_.vd + g.a_com_bias - request.a_com_W).norm(), kTol)
        << "d/dt (5), trial " << trial;
    EXPECT_LT((g.J_ang * out_.vd + g.ang_bias - request.wd_base_W).norm(), kTol)
        << "trial " << trial;
    EXPECT_LT(out_.velocity_residual, kTol);
    EXPECT_LT(out_.acceleration_residual, kTol);
    // The reported residual vectors are the true ones.
    EXPECT_LT(MaxAbs(out_.contact_velocity_W - g.Jc * out_.v), kTol);
    EXPECT_LT(MaxAbs(out_.contact_acceleration_W - (g.Jc * out_.vd + g.Jcd_v)), kTol);
  }
}

// (d) Turning at yaw rate w with forward speed v: the four wheels have fixed axes, so the left
// and right wheels roll at different speeds (the forward components are met exactly) but the
// contact points also move sideways at w (x_k - x_G), which no wheel rate can cancel (skid
// steering). The residual is exactly that lateral skid: small for a gentle turn, reported.
TEST_F(MotionGeneratorTest, TurningIsDifferentialRollingPlusTheReportedSkid) {
  const Eigen::VectorXd q = robot_.NominalQ();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(model_.nv());
  const double speed = 1.0;
  const double yaw_rate = 0.1;  // rad/s: a 10 m radius at 1 m/s
  wbc::MotionRequest request;
  request.v_com_W = Eigen::Vector3d(speed, 0.0, 0.0);
  request.w_base_W = Eigen::Vector3d(0.0, 0.0, yaw_rate);
  request.a_com_W = request.w_base_W.cross(request.v_com_W);  // steady turn
  const wbc::MotionStatus status = generator_.Update(q, v, request, &out_);

  const Constraints c = Evaluate(model_, q, out_.v, r_);
  double skid_squared = 0.0;
  for (int k = 0; k < 4; ++k) {
    // Rigid motion of the quadruped (legs still): contact point velocity v_G + w x (P - G).
    const Eigen::Vector3d v_P = request.v_com_W + request.w_base_W.cross(c.P.col(k) - c.p_G);
    EXPECT_NEAR(out_.qd_wheels(k), v_P.x() / r_, kTol) << "wheel " << k;
    EXPECT_NEAR(out_.contact_velocity_W(3 * k), 0.0, kTol) << "wheel " << k;
    EXPECT_NEAR(out_.contact_velocity_W(3 * k + 1), v_P.y(), kTol) << "wheel " << k;
    EXPECT_NEAR(out_.contact_velocity_W(3 * k + 2), 0.0, kTol) << "wheel " << k;
    // Eq. (7b): the skid (0, w dx, 0) is constant in base axes, so d/dt (Jc v) = w x skid =
    // (-w^2 dx, 0, 0) lies along the rolling direction, and the wheel acceleration cancels it
    // (the contact x velocity changes by -r per rad/s^2 for the +y spin axis).
    const double dx = c.P(0, k) - c.p_G.x();
    EXPECT_NEAR(out_.qdd_wheels(k), -yaw_rate * yaw_rate * dx / r_, kTol) << "wheel " << k;
    skid_squared += v_P.y() * v_P.y();
  }
  // Differential speeds: the outer (right, y < 0) wheels of a left turn roll faster.
  EXPECT_GT(out_.qd_wheels(1), out_.qd_wheels(0) + 0.1);
  EXPECT_GT(out_.qd_wheels(3), out_.qd_wheels(2) + 0.1);
  EXPECT_NEAR(out_.velocity_residual, std::sqrt(skid_squared), kTol);
  EXPECT_LT(out_.acceleration_residual, kTol);
  // The hard rows hold even when the rolling rows cannot: CoM and base as requested.
  EXPECT_LT((c.J_com * out_.v - request.v_com_W).norm(), kTol);
  EXPECT_LT((c.J_ang * out_.v - request.w_base_W).norm(), kTol);
  EXPECT_LT((c.J_com * out_.vd + c.a_com_bias - request.a_com_W).norm(), kTol);
  EXPECT_LT((c.J_ang * out_.vd + c.ang_bias - request.wd_base_W).norm(), kTol);
  EXPECT_LT(MaxAbs(out_.contact_velocity_W - c.Jc * out_.v), kTol);

  // Small next to sideways motion at the same speed: skid w |x_k - x_G| ~ 0.04 m/s per wheel
  // against 1 m/s per wheel. Not zero, so not kOk at the default 1e-6 m/s tolerance.
  EXPECT_GT(out_.velocity_residual, 1e-3);
  EXPECT_LT(out_.velocity_residual, 0.1 * 2.0 * speed);
  EXPECT_EQ(status, wbc::MotionStatus::kNotRealizable);

  // The skid is linear in the yaw rate: half the rate, half the residual.
  const double residual = out_.velocity_residual;
  request.w_base_W *= 0.5;
  request.a_com_W = request.w_base_W.cross(request.v_com_W);
  generator_.Update(q, v, request, &out_);
  EXPECT_NEAR(out_.velocity_residual, 0.5 * residual, kTol);

  // With a tolerance above the skid, a gentle turn is accepted as rolling.
  wbc::MotionGeneratorParams params = robot_.Params();
  params.velocity_tolerance = 0.1;
  params.acceleration_tolerance = 0.1;
  wbc::MotionGenerator lenient(model_, params);
  EXPECT_EQ(lenient.Update(q, v, request, &out_), wbc::MotionStatus::kOk)
      << out_.velocity_residual << " " << out_.acceleration_residual;
}

// (d) Pure sideways motion: no wheel rate helps, all four contacts slip at the full 1 m/s, and
// the residual says so (sqrt(4) m/s); the base still does what was asked.
TEST_F(MotionGeneratorTest, SidewaysMotionIsReportedAsNotRealizable) {
  const Eigen::VectorXd q = robot_.NominalQ();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(model_.nv());
  wbc::MotionRequest request;
  request.v_com_W = Eigen::Vector3d(0.0, 1.0, 0.0);
  request.a_com_W = Eigen::Vector3d(0.0, 0.3, 0.0);
  EXPECT_EQ(generator_.Update(q, v, request, &out_), wbc::MotionStatus::kNotRealizable);
  EXPECT_NEAR(out_.velocity_residual, 2.0, kTol);
  EXPECT_NEAR(out_.acceleration_residual, 2.0 * 0.3, kTol);
  EXPECT_LT(out_.qd_wheels.norm(), kTol);
  EXPECT_LT(out_.qdd_wheels.norm(), kTol);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(out_.contact_velocity_W(3 * k + 1), 1.0, kTol);
  EXPECT_LT((out_.base_twist.tail<3>() - request.v_com_W).norm(), kTol);
}

TEST_F(MotionGeneratorTest, InvalidInputGivesZeroMotion) {
  const Eigen::VectorXd q = robot_.NominalQ();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(model_.nv());
  wbc::MotionRequest request;
  request.v_com_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  ASSERT_EQ(generator_.Update(q, v, request, &out_), wbc::MotionStatus::kOk);
  request.w_base_W.z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(generator_.Update(q, v, request, &out_), wbc::MotionStatus::kInvalidInput);
  EXPECT_EQ(out_.v.norm(), 0.0);
  EXPECT_EQ(out_.qd_wheels.norm(), 0.0);
  request.w_base_W.z() = 0.0;
  const Eigen::VectorXd q_short = q.head(model_.nq() - 1);
  EXPECT_EQ(generator_.Update(q_short, v, request, &out_), wbc::MotionStatus::kInvalidInput);
  Eigen::VectorXd q_zero_quat = q;
  q_zero_quat.segment<4>(3).setZero();
  EXPECT_EQ(generator_.Update(q_zero_quat, v, request, &out_), wbc::MotionStatus::kInvalidInput);
  EXPECT_STREQ(wbc::ToString(out_.status), "invalid_input");
}

// (e) No heap allocation in the update (both overloads, a rolling and a skidding request).
TEST_F(MotionGeneratorTest, UpdateDoesNotAllocate) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "allocations not countable here";
  const Eigen::VectorXd q = robot_.NominalQ();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model_.nv());
  v(6) = 0.2;
  const Eigen::VectorXd qdd = Eigen::VectorXd::Constant(model_.num_joints(), 0.1);
  wbc::MotionRequest rolling;
  rolling.v_com_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  wbc::MotionRequest turning = rolling;
  turning.w_base_W = Eigen::Vector3d(0.0, 0.0, 0.3);
  generator_.Update(q, v, qdd, rolling, &out_);  // warm-up outside the guard

  int ok = 0;
  wbcd::test::NoAllocGuard guard;
  AllowEigenMalloc(false);
  for (int i = 0; i < 10; ++i) {
    ok += generator_.Update(q, v, rolling, &out_) == wbc::MotionStatus::kNotRealizable;
    ok += generator_.Update(q, v, qdd, turning, &out_) == wbc::MotionStatus::kNotRealizable;
  }
  AllowEigenMalloc(true);
  EXPECT_EQ(guard.count(), 0);
  EXPECT_EQ(ok, 20);  // the leg rate v(6) makes the rolling request skid too: both are reported
}

}  // namespace
