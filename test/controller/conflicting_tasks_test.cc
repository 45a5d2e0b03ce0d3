// The paper's claim, measured: when a lower-priority task conflicts with a higher one, the
// null-space formulation protects the higher task, and the weighted QP does not.
//
// The conflict: the arm is stretched straight (elbow and wrist at zero, a kinematic singularity)
// and its end-effector target lies 5 mm further along the arm, out of reach. The arm cannot
// move its end effector along its own axis; only moving the trunk can, and the CoM task (highest
// priority) wants the trunk to hold still. In the weighted QP the end effector's demand pulls
// the CoM; in Algorithm 1 the reach direction of J_ee|pre is empty once the CoM task's
// directions are projected out, eq. (20) truncates it, and the CoM is left alone.
// docs/controller.md reports the table this test prints.

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "daemon/config/config.h"
#include "wbc/controller/controller.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/standing_posture.h"

namespace {

struct Errors {
  double com = 0.0;  // CoM linear acceleration error [m/s^2]
  double wheels = 0.0;
  double ee = 0.0;
};

int FindTask(const wbc::Controller& c, const std::string& type) {
  for (int i = 0; i < c.num_tasks(); ++i) {
    if (c.task(i).type() == type) return i;
  }
  return -1;
}

// How far beyond the stretched arm's tip the target lies [m]. Small, so that the demand
// (kp 400 1/s^2 x 5 mm = 2 m/s^2 along the arm) stays inside the torque and friction limits:
// the conflict is kinematic, not a saturation.
constexpr double kReach = 0.005;

Errors MeanErrors(wbc::Formulation formulation, int cases, bool contact_consistent = true) {
  const wbcd::LoadedRobot robot =
      wbcd::LoadConfigAndModel(std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml");
  const wbc::Model& model = robot.model;
  wbc::ControllerSetup setup;
  setup.config = robot.config.controller;
  setup.config.formulation = formulation;
  setup.config.contact_consistent_nullspace = contact_consistent;
  // Equal weights: this test measures what the maps' projections protect, not what the weights
  // do (config/wbcd.yaml weights the CoM 100 times the others: docs/controller.md, "Priority in
  // the weights").
  for (wbc::TaskConfig& t : setup.config.tasks) t.weight.setOnes();
  setup.wheel_radius_m = robot.config.robot.wheel_radius_m;
  setup.end_effector_frame = robot.config.robot.end_effector_frame;
  wbc::Controller controller(model, setup);
  const int com = FindTask(controller, "com");
  const int wheels = FindTask(controller, "wheels");
  const int ee = FindTask(controller, "end_effector");
  EXPECT_GE(com, 0);
  EXPECT_GE(wheels, 0);
  EXPECT_GE(ee, 0);

  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  wbc::Workspace ws(model);
  const int ee_frame = model.FindFrame("arm_ee");
  const int shoulder = model.FindJoint("arm_2");
  Errors sum;
  for (int k = 0; k < cases; ++k) {
    wbc::ControllerState state = controller.MakeState();
    state.q = wbc::StandingConfiguration(model, robot.config.robot.nominal_posture,
                                         robot.config.robot.wheel_radius_m);
    const int arm = 7 + 16;                  // q index of arm_1
    state.q(arm + 0) = 1.0 * u(rng);         // yaw
    state.q(arm + 1) = -0.3 + 0.3 * u(rng);  // shoulder pitch, pointing forward and up
    state.q(arm + 2) = 0.0;                  // elbow straight
    state.q(arm + 3) = 1.0 * u(rng);         // wrist roll along the arm
    state.q(arm + 4) = 0.0;                  // wrist pitch straight
    state.q(arm + 5) = 1.0 * u(rng);
    wbc::ForwardKinematics(model, state.q, state.v, &ws);
    const wbc::RigidTransform X_WE = wbc::FramePose(model, ws, ee_frame);
    const Eigen::Vector3d p_WS = ws.X_WB[static_cast<std::size_t>(shoulder)].translation();
    const Eigen::Vector3d along = (X_WE.translation() - p_WS).normalized();

    wbc::ControllerReference ref = controller.MakeReference();
    ref.posture = state.q.tail(model.num_joints());
    ref.p_WG = wbc::ComputeCenterOfMass(model, state.q, wbc::BodySubset::kQuadruped, &ws);
    ref.q_wheel = state.q.segment<4>(7 + 12);
    ref.R_WB = Eigen::Quaterniond(ws.X_WB[0].rotation());
    ref.p_WE = X_WE.translation() + kReach * along;  // out of reach along the arm
    ref.R_WE = Eigen::Quaterniond(X_WE.rotation());
    wbc::ControllerOutput out = controller.MakeOutput();
    EXPECT_EQ(controller.Update(state, ref, &out), wbc::ControllerStatus::kOk)
        << wbc::qp::ToString(out.qp_status);
    sum.com += out.task_error.segment<3>(controller.task_row(com) + 3).norm();
    sum.wheels += out.task_error.segment<4>(controller.task_row(wheels)).norm();
    sum.ee += out.task_error.segment<3>(controller.task_row(ee) + 3).norm();
  }
  return {sum.com / cases, sum.wheels / cases, sum.ee / cases};
}

TEST(ConflictingTasks, NullSpaceFormulationProtectsTheCoM) {
  constexpr int kCases = 20;
  const Errors opspace = MeanErrors(wbc::Formulation::kNullspaceOpspace, kCases);
  const Errors printed =
      MeanErrors(wbc::Formulation::kNullspaceOpspace, kCases, /*contact_consistent=*/false);
  const Errors jointspace = MeanErrors(wbc::Formulation::kNullspaceJointspace, kCases);
  const Errors weighted = MeanErrors(wbc::Formulation::kWeighted, kCases);
  std::printf("mean acceleration errors over %d conflicting cases [m/s^2 | rad/s^2]\n", kCases);
  std::printf("| formulation | CoM | wheels | end effector |\n|---|---|---|---|\n");
  const auto row = [](const char* name, const Errors& e) {
    std::printf("| %s | %.3g | %.3g | %.3g |\n", name, e.com, e.wheels, e.ee);
  };
  row("nullspace_opspace (Phi = Nc inv(M), default)", opspace);
  row("nullspace_opspace (inv(M), as printed)", printed);
  row("nullspace_jointspace", jointspace);
  row("weighted", weighted);
  // The margin: the null-space CoM error is at most a tenth of the weighted one, and the
  // weighted baseline really is disturbed (at least 0.05 m/s^2 of CoM acceleration error).
  EXPECT_GT(weighted.com, 0.05);
  EXPECT_LT(opspace.com, 0.1 * weighted.com);
}

}  // namespace
