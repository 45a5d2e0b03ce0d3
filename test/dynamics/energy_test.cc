// Energy: along a passive forward-dynamics run (no friction, constant joint torques, the base
// unactuated), the kinetic energy's rate is dT/dt = v' (tau - G): the Coriolis forces do no work
// and gravity's work is -dU/dt.

#include <gtest/gtest.h>

#include <random>

#include "test/dynamics/dynamics_test_util.h"
#include "wbc/dynamics/configuration.h"
#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/energy.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/rnea.h"

namespace {

using wbcd::test::CentralDifference;
using wbcd::test::FiniteDifference;
using wbcd::test::Towrisir;

TEST(Energy, KineticEnergyIsHalfVMV) {
  const wbc::Model& model = Towrisir();
  wbc::Workspace ws(model);
  std::mt19937 rng(41);
  for (int trial = 0; trial < 20; ++trial) {
    const wbcd::test::State s = wbcd::test::RandomState(model, &rng);
    wbc::ForwardKinematics(model, s.q, s.v, &ws);
    wbc::CrbaAtPlacements(model, &ws);
    const double T = wbc::KineticEnergy(model, ws);
    EXPECT_NEAR(T, 0.5 * s.v.dot(ws.M * s.v), 1e-12 * std::max(1.0, T));
    // dU/dq along any direction is G: U's derivative along e_k is G_k.
    const Eigen::VectorXd G = wbc::Gravity(model, s.q, &ws);
    for (int k = 0; k < model.nv(); ++k) {
      wbc::Workspace ws_fd(model);
      Eigen::VectorXd q(model.nq());
      const FiniteDifference fd = CentralDifference(
          [&](double t) {
            wbc::Integrate(model, s.q, Eigen::VectorXd::Unit(model.nv(), k), t, q);
            wbc::ForwardKinematics(model, q, &ws_fd);
            return Eigen::VectorXd::Constant(1, wbc::PotentialEnergy(model, ws_fd));
          },
          1e-4,
          // U sums m_i g z_i over bodies within ~3 m of the origin: that is its rounding scale.
          model.total_mass() * 9.81 * 3.0);
      EXPECT_LE(std::abs(fd.derivative(0) - G(k)), fd.bound) << "k " << k;
    }
  }
}

TEST(Energy, KineticEnergyRateAlongPassiveRun) {
  const wbc::Model& model = Towrisir();
  wbc::Workspace ws(model);
  wbc::Workspace ws_fd(model);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> torque(-20.0, 20.0);
  for (int run = 0; run < 2; ++run) {
    wbcd::test::State s = wbcd::test::RandomState(model, &rng);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.nv());
    if (run == 1) {
      for (int i = 6; i < model.nv(); ++i) tau(i) = torque(rng);
    }
    const double dt = 1e-3;
    for (int step = 0; step <= 300; ++step) {
      const Eigen::VectorXd vd = wbc::ForwardDynamics(model, s.q, s.v, tau, &ws);
      if (step % 30 == 0) {
        const Eigen::VectorXd G = wbc::Gravity(model, s.q, &ws);
        const double power = s.v.dot(tau - G);
        // dT/dt along the flow through (q, v): q moves with v, v with vd.
        Eigen::VectorXd q(model.nq());
        const FiniteDifference fd = CentralDifference(
            [&](double t) {
              wbc::Integrate(model, s.q, s.v, t, q);
              const Eigen::VectorXd v = s.v + t * vd;
              wbc::ForwardKinematics(model, q, v, &ws_fd);
              return Eigen::VectorXd::Constant(1, wbc::KineticEnergy(model, ws_fd));
            },
            1e-4);
        EXPECT_LE(std::abs(fd.derivative(0) - power), fd.bound)
            << "run " << run << " step " << step << " dT/dt " << fd.derivative(0) << " power "
            << power;
      }
      // Semi-implicit Euler on the configuration manifold.
      s.v += dt * vd;
      wbc::Integrate(model, s.q, s.v, dt, s.q);
    }
  }
}

}  // namespace
