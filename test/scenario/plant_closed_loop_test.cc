// The plant's errors reach the closed loop (docs/simulation.md, "The plant"): the controller
// (config/wbcd.yaml, its nominal model) stands the simulated robot for 1.5 s, once as the model
// says, once pushed along x, once with a payload in the hand. The push must move the CoM off its
// reference and the payload must pull the hand off its own; both would stay at the nominal run's
// errors if the plant ignored the keys. (That the payload weighs what it should is checked by the
// arm's statics in sim_plant_terrain_test.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "daemon/config/config.h"
#include "daemon/config/controller_setup.h"
#include "scenario/closed_loop.h"
#include "test/sim_backend/sim_test_util.h"

namespace {

struct Errors {
  double com_max_m = 0.0;   // max |p_WG - p_WG_ref| [m]
  double ee_max_m = 0.0;    // max |p_WE - p_WE_ref| [m]
  double ee_z_end_m = 0.0;  // p_WE_z - ref at the end [m]
  int failures = 0;
};

Errors Stand(const std::function<void(wbcd::sim::SimWorldParams*)>& plant) {
  const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(wbcd::test::kSimConfig);
  wbcd::sim::ClosedLoopSetup setup;
  setup.controller = wbcd::ControllerSetupFrom(robot.config);
  setup.nominal_posture = robot.config.robot.nominal_posture;
  setup.backend.initial_q = wbcd::test::NominalStandingQ(robot);
  setup.backend.world.wheel_radius_m = robot.config.robot.wheel_radius_m;
  plant(&setup.backend.world);
  wbcd::sim::ClosedLoop loop(robot.model, setup);
  Errors e;
  wbcd::sim::TickRecord rec;
  for (int k = 0; k < 1500; ++k) {
    if (!loop.Step(&rec)) {
      ADD_FAILURE() << "the loop broke at t = " << rec.t_s;
      break;
    }
    if (rec.status != wbc::ControllerStatus::kOk) ++e.failures;
    e.com_max_m = std::max(e.com_max_m, (rec.p_WG - rec.p_WG_ref).norm());
    e.ee_max_m = std::max(e.ee_max_m, (rec.p_WE - rec.p_WE_ref).norm());
    e.ee_z_end_m = rec.p_WE.z() - rec.p_WE_ref.z();
  }
  return e;
}

TEST(PlantClosedLoopTest, APushAndAPayloadReachThePlant) {
  const Errors nominal = Stand([](auto*) {});
  const Errors pushed = Stand([](wbcd::sim::SimWorldParams* w) {
    w->base_pulses = {wbcd::sim::WrenchPulse{
        .time_s = 0.3, .duration_s = 0.2, .force_W_n = Eigen::Vector3d(200.0, 0.0, 0.0)}};
  });
  const Errors loaded = Stand([](wbcd::sim::SimWorldParams* w) {
    w->plant.payload_mass_kg = 1.0;  // at the end-effector frame's origin
  });
  std::printf(
      "CoM error max: nominal %.5f m, pushed %.5f m; hand error max: nominal %.5f m, "
      "1 kg payload %.5f m (z at the end %+.5f m)\n",
      nominal.com_max_m, pushed.com_max_m, nominal.ee_max_m, loaded.ee_max_m, loaded.ee_z_end_m);
  EXPECT_EQ(nominal.failures, 0);
  EXPECT_EQ(pushed.failures, 0);
  EXPECT_EQ(loaded.failures, 0);
  // 40 N s on 90 kg: the CoM leaves its reference by millimetres (5.2 mm measured), a hundred
  // times the nominal 0.04 mm.
  EXPECT_LT(nominal.com_max_m, 1e-3);
  EXPECT_GT(pushed.com_max_m, 2e-3);
  // The controller's model has no payload: 1 kg (a seventh of the arm) pulls the hand
  // centimetres off its reference (13 cm at most, measured; the end-effector task has kp 200).
  EXPECT_LT(nominal.ee_max_m, 1e-3);
  EXPECT_GT(loaded.ee_max_m, 1e-2);
}

}  // namespace
