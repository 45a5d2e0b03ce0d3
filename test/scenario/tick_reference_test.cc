// The controller tick against its reference implementation (ControllerSetup::reference_tick: the
// tick before the speed-ups of docs/benchmarks.md) on recorded ticks of the door mission: the
// states and references the closed loop of config/scenarios/door.yaml gives the controller, from
// the standing start through the drive, the push and the release. At each sampled tick both
// ticks run on the same input (each controller warm-started from its own last sample) and their
// torques, predicted contact forces and task errors must agree within rounding.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "daemon/config/config.h"
#include "daemon/config/controller_setup.h"
#include "scenario/closed_loop.h"
#include "scenario/scenario.h"
#include "scenario/scenario_loop.h"
#include "wbc/controller/controller.h"

namespace {

struct Mismatch {
  double tau = 0.0;    // max |tau - tau_ref| / (1 + |tau_ref|_inf)
  double force = 0.0;  // the same for the predicted contact forces
  double error = 0.0;  // and for the task acceleration errors
  int compared = 0;    // ticks where both were kOk
  int status_differ = 0;
};

double RelativeInf(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / (1.0 + b.lpNorm<Eigen::Infinity>());
}

Mismatch ReplayDoor(wbc::Formulation formulation) {
  const wbcd::sim::Scenario scenario =
      wbcd::sim::LoadScenario(std::string(WBCD_SOURCE_DIR) + "/config/scenarios/door.yaml", {});
  const wbcd::LoadedRobot robot =
      wbcd::LoadConfigAndModel(scenario.controller_config, nullptr, scenario.config_overrides);
  const wbc::ControllerSetup controller = wbcd::ControllerSetupFrom(robot.config);
  const wbcd::sim::ClosedLoopSetup setup = wbcd::sim::ScenarioLoopSetup(
      scenario, robot.model, controller, robot.config.robot.nominal_posture,
      robot.config.robot.wheel_radius_m, robot.config.control_period_s);
  wbcd::sim::ClosedLoop loop(robot.model, setup);

  wbc::ControllerSetup fast_setup = controller;
  fast_setup.config.formulation = formulation;
  wbc::ControllerSetup reference_setup = fast_setup;
  reference_setup.reference_tick = true;
  wbc::Controller fast(robot.model, fast_setup);
  wbc::Controller reference(robot.model, reference_setup);
  wbc::ControllerOutput out = fast.MakeOutput();
  wbc::ControllerOutput out_ref = reference.MakeOutput();

  Mismatch m;
  wbcd::sim::TickRecord rec;
  const int ticks = 8300;  // through the release (door.yaml: contact from 7 s, release to 8.2 s)
  for (int k = 0; k < ticks; ++k) {
    if (!loop.Step(&rec)) {
      ADD_FAILURE() << "the loop broke at t = " << rec.t_s;
      break;
    }
    const bool contact_phase = rec.t_s > 6.8;
    if (k % (contact_phase ? 10 : 200) != 0) continue;
    const auto s = fast.Update(loop.last_state(), loop.last_reference(), &out);
    const auto s_ref = reference.Update(loop.last_state(), loop.last_reference(), &out_ref);
    if (s != s_ref) ++m.status_differ;
    if (s != wbc::ControllerStatus::kOk || s_ref != wbc::ControllerStatus::kOk) continue;
    ++m.compared;
    m.tau = std::max(m.tau, RelativeInf(out.tau, out_ref.tau));
    m.force = std::max(m.force, RelativeInf(out.contact_force, out_ref.contact_force));
    m.error = std::max(m.error, RelativeInf(out.task_error, out_ref.task_error));
  }
  return m;
}

class TickReference : public ::testing::TestWithParam<wbc::Formulation> {};

TEST_P(TickReference, SameTorquesOnTheDoorMissionsTicks) {
  const Mismatch m = ReplayDoor(GetParam());
  std::printf(
      "%s: %d ticks compared, max relative difference: tau %.2e, contact force %.2e, "
      "task error %.2e\n",
      wbc::ToString(GetParam()), m.compared, m.tau, m.force, m.error);
  EXPECT_EQ(m.status_differ, 0);
  EXPECT_GT(m.compared, 150);
  // The QP's tolerance is about 1e-9 of the torques' scale; rounding of the two maps is smaller.
  EXPECT_LT(m.tau, 1e-7);
  EXPECT_LT(m.force, 1e-7);
  EXPECT_LT(m.error, 1e-6);  // the posture rows of the joint-space cost: 7e-8 measured
}

INSTANTIATE_TEST_SUITE_P(FasterFormulations, TickReference,
                         ::testing::Values(wbc::Formulation::kNullspaceOpspace,
                                           wbc::Formulation::kNullspaceJointspace,
                                           wbc::Formulation::kHierarchical),
                         [](const auto& info) { return std::string(wbc::ToString(info.param)); });

}  // namespace
