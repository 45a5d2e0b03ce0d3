// Priority, measured on the TowrISIR model of config/wbcd.yaml:
//  - strict hierarchy: in the `hierarchical` formulation a lower task cannot change a higher
//    task's optimum. Each case is solved twice with the whole stack (CoM, wheels, end effector,
//    posture), the second time with every task below p asking for something else; the
//    acceleration errors of tasks 0..p must not change.
//    The cases conflict on purpose: the end-effector target lies beyond the stretched arm's
//    reach and the CoM is asked for more horizontal acceleration than friction allows, at the
//    exact singularity (elbow and wrist straight) and near it (elbow 0.02 and 0.1 rad bent).
//    The same measurement of the other formulations is printed (docs/controller.md, "The strict
//    hierarchy", has the table);
//  - every formulation solves with 0, 1, 2, 3 and 4 wheels in contact, within the limits;
//  - an inconsistent reference (wheels at 3 rad/s, the CoM held) is answered with the QP's
//    least-squares compromise by every formulation, never a failure.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <random>

#include "daemon/config/config.h"
#include "wbc/controller/controller.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"

namespace {

const wbcd::LoadedRobot& Robot() {
  static const wbcd::LoadedRobot robot =
      wbcd::LoadConfigAndModel(std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml");
  return robot;
}

constexpr wbc::Formulation kAll[] = {wbc::Formulation::kNullspaceOpspace,
                                     wbc::Formulation::kNullspaceJointspace,
                                     wbc::Formulation::kWeighted, wbc::Formulation::kHierarchical};

wbc::ControllerSetup StackSetup(wbc::Formulation formulation, int num_tasks) {
  const wbcd::LoadedRobot& robot = Robot();
  wbc::ControllerSetup setup;
  setup.config = robot.config.controller;
  setup.config.formulation = formulation;
  setup.config.tasks.resize(static_cast<std::size_t>(num_tasks));
  setup.wheel_radius_m = robot.config.robot.wheel_radius_m;
  setup.end_effector_frame = robot.config.robot.end_effector_frame;
  // No load estimate: it turns the end-effector task's error into a wrench in h (hand_load.h),
  // so two references of a lower task would be solved against two different dynamics.
  setup.config.hand_load = wbc::HandLoadParams{};
  return setup;
}

struct Case {
  wbc::ControllerState state;
  wbc::ControllerReference ref;
};

// The arm stretched forward with the elbow bent by `elbow` [rad] (0: the exact singularity),
// the end-effector target `reach` [m] beyond the tip along the shoulder-tip line, and the CoM
// asked for `com_accel` [m/s^2] along x on top of holding its position.
Case MakeCase(const wbc::Controller& controller, std::mt19937* rng, double elbow, double reach,
              double com_accel) {
  const wbcd::LoadedRobot& robot = Robot();
  const wbc::Model& model = robot.model;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Case c{controller.MakeState(), controller.MakeReference()};
  wbc::ControllerState& state = c.state;
  state.q(2) = 0.5785;
  state.q.tail(model.num_joints()) = robot.config.robot.nominal_posture;
  const int arm = 7 + 16;  // q index of arm_1
  state.q(arm + 0) = 0.8 * u(*rng);
  state.q(arm + 1) = -0.3 + 0.3 * u(*rng);
  state.q(arm + 2) = elbow;
  state.q(arm + 3) = u(*rng);
  state.q(arm + 4) = 0.0;
  state.q(arm + 5) = u(*rng);
  for (int i = 0; i < model.nv(); ++i) state.v(i) = 0.05 * u(*rng);
  wbc::Workspace ws(model);
  wbc::ForwardKinematics(model, state.q, state.v, &ws);
  const wbc::RigidTransform X_WE = wbc::FramePose(model, ws, model.FindFrame("arm_ee"));
  const Eigen::Vector3d p_WS =
      ws.X_WB[static_cast<std::size_t>(model.FindJoint("arm_2"))].translation();
  const Eigen::Vector3d along = (X_WE.translation() - p_WS).normalized();
  wbc::ControllerReference& ref = c.ref;
  ref.posture = robot.config.robot.nominal_posture;
  ref.p_WG = wbc::ComputeCenterOfMass(model, state.q, wbc::BodySubset::kQuadruped, &ws);
  ref.a_WG = Eigen::Vector3d(com_accel, 0.0, 0.0);
  ref.q_wheel = state.q.segment<4>(7 + 12);
  ref.qd_wheel.setConstant(2.0);
  ref.R_WB = Eigen::Quaterniond(ws.X_WB[0].rotation());
  ref.p_WE = X_WE.translation() + reach * along;
  ref.R_WE = Eigen::Quaterniond(X_WE.rotation());
  return c;
}

// Largest change of the acceleration errors of tasks 0..p [task units] when every task below p
// asks for something else: the end-effector target 0.3 m away in another direction and turned,
// the posture 0.3 rad off on every joint, the wheels at another rate. In a strict hierarchy
// nothing a lower task asks can change a higher task's optimum. (Changing the references and not
// the stack keeps the QP's Jacobi scale, which depends on the tasks' maps only, the same.)
double HigherTaskChange(wbc::Formulation formulation, const Case& c, int p, int* failures) {
  const int K = static_cast<int>(Robot().config.controller.tasks.size());
  wbc::Controller a(Robot().model, StackSetup(formulation, K));
  wbc::Controller b(Robot().model, StackSetup(formulation, K));
  wbc::ControllerReference other = c.ref;
  if (p < 1) other.qd_wheel = Eigen::Vector4d(-3.0, 1.0, 4.0, 0.5);
  if (p < 2) {
    other.p_WE += Eigen::Vector3d(-0.1, 0.25, -0.15);
    other.R_WE = other.R_WE * Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()));
  }
  other.posture.array() += 0.3;
  wbc::ControllerOutput out_a = a.MakeOutput();
  wbc::ControllerOutput out_b = b.MakeOutput();
  const bool ok = a.Update(c.state, c.ref, &out_a) == wbc::ControllerStatus::kOk &&
                  b.Update(c.state, other, &out_b) == wbc::ControllerStatus::kOk;
  if (!ok) {
    ++*failures;
    return 0.0;
  }
  const int rows = a.task_row(p + 1);
  return (out_a.task_error.head(rows) - out_b.task_error.head(rows)).cwiseAbs().maxCoeff();
}

struct Conflict {
  const char* name;
  double elbow;      // [rad]
  double reach;      // [m]
  double com_accel;  // [m/s^2]
};

// Beyond reach by 5 cm, and 8 m/s^2 of CoM acceleration against mu g = 5.9 m/s^2.
constexpr Conflict kConflicts[] = {
    {"exact singularity", 0.0, 0.05, 8.0},
    {"elbow 0.02 rad", 0.02, 0.05, 8.0},
    {"elbow 0.1 rad", 0.1, 0.05, 8.0},
};

TEST(StrictHierarchy, LowerTasksCannotChangeAHigherTasksOptimum) {
  constexpr int kCases = 5;
  // |change| of the errors of the CoM (p = 0), CoM and wheels (p = 1), CoM, wheels and end
  // effector (p = 2), worst over the cases.
  std::printf("worst change of the higher tasks' acceleration errors when the lower ones change\n");
  std::printf(
      "| formulation | configuration | CoM | + wheels | + end effector | QP failures |\n"
      "|---|---|---|---|---|---|\n");
  for (const Conflict& conflict : kConflicts) {
    for (const wbc::Formulation f : kAll) {
      double worst[3] = {0.0, 0.0, 0.0};
      int failures = 0;
      wbc::Controller probe(Robot().model, StackSetup(f, 1));
      std::mt19937 rng(7);
      for (int k = 0; k < kCases; ++k) {
        const Case c = MakeCase(probe, &rng, conflict.elbow, conflict.reach, conflict.com_accel);
        for (int p = 0; p < 3; ++p) {
          worst[p] = std::max(worst[p], HigherTaskChange(f, c, p, &failures));
        }
      }
      std::printf("| %s | %s | %.2e | %.2e | %.2e | %d |\n", wbc::ToString(f), conflict.name,
                  worst[0], worst[1], worst[2], failures);
      if (f == wbc::Formulation::kHierarchical) {
        EXPECT_EQ(failures, 0) << conflict.name;
        // Strict up to the solver's tolerances: 1e-6 task units (m/s^2, rad/s^2) against
        // errors of 1-10.
        for (int p = 0; p < 3; ++p) EXPECT_LT(worst[p], 1e-6) << conflict.name << " task " << p;
      }
      if (f == wbc::Formulation::kWeighted) {
        // The measurement can fail: without priority the lower tasks do move the CoM.
        EXPECT_GT(worst[0], 1e-2) << conflict.name;
      }
    }
  }
}

// The nested null-space basis and the unconstrained step of HierarchicalQp against its reference
// form (the basis of all stacked rows at every level, every level through the solver) on the
// conflicting cases, where friction is active: the same torques within rounding.
TEST(StrictHierarchy, NestedBasisGivesTheReferenceFormsTorques) {
  const int K = static_cast<int>(Robot().config.controller.tasks.size());
  wbc::ControllerSetup fast_setup = StackSetup(wbc::Formulation::kHierarchical, K);
  // The slip reaction off: these states' random velocities flag wheels as slipping, their halved
  // pyramids make the posture level (one direction of motion left, six of internal force held by
  // the 1e-12-scaled regularization alone, cond(H) ~ 1e12) so degenerate that the two forms'
  // solves end 6 % apart in its error on 2 of the 30 ticks (docs/controller.md, "The strict
  // hierarchy"); what is compared here is the basis and the unconstrained step.
  fast_setup.config.slip.friction_scale = 1.0;
  wbc::ControllerSetup reference_setup = fast_setup;
  reference_setup.reference_tick = true;
  wbc::Controller fast(Robot().model, fast_setup);
  wbc::Controller reference(Robot().model, reference_setup);
  wbc::ControllerOutput out = fast.MakeOutput();
  wbc::ControllerOutput out_ref = reference.MakeOutput();
  int constrained = 0;
  int levels_differ = 0;
  double worst = 0.0;               // ticks with the same levels solved
  double worst_other_levels = 0.0;  // the others
  for (const Conflict& conflict : kConflicts) {
    std::mt19937 rng(3);
    for (int k = 0; k < 5; ++k) {
      const Case c = MakeCase(fast, &rng, conflict.elbow, conflict.reach, conflict.com_accel);
      // Twice: the second tick starts from each level's warm start.
      for (int tick = 0; tick < 2; ++tick) {
        ASSERT_EQ(fast.Update(c.state, c.ref, &out), wbc::ControllerStatus::kOk);
        ASSERT_EQ(reference.Update(c.state, c.ref, &out_ref), wbc::ControllerStatus::kOk);
        // A lower level whose feasible set is (numerically) the point x* left by the levels
        // above may end as "infeasible" in either form, on round-off: the torques are x* then.
        const bool same_levels =
            fast.hierarchy()->levels_solved() == reference.hierarchy()->levels_solved();
        if (!same_levels) ++levels_differ;
        if (out_ref.qp_active_constraints > 0) ++constrained;
        double& w = same_levels ? worst : worst_other_levels;
        w = std::max(w, (out.tau - out_ref.tau).lpNorm<Eigen::Infinity>() /
                            (1.0 + out_ref.tau.lpNorm<Eigen::Infinity>()));
      }
    }
  }
  std::printf(
      "nested basis vs reference form: %d of 30 ticks constrained, %d with other levels solved, "
      "tau %.2e relative (%.2e where the levels differ)\n",
      constrained, levels_differ, worst, worst_other_levels);
  EXPECT_GT(constrained, 10);  // the comparison covers the solver path, not only the fast one
  // At these saturated vertices (friction on several wheels, torque bounds) the optimum moves
  // with round-off within the solver's feasibility tolerance, 1e-10 (1 + |b|) on rows of size
  // 1e2-1e3: measured 2.3e-8 (2.0e-7 where the levels differ). A wrong basis gives 1e-1 and more.
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_other_levels, 1e-6);
}

// Wheels LF RF LH RH in contact: 0, 1, 2, 3 and 4 of them.
constexpr std::array<bool, 4> kContactSets[] = {{false, false, false, false},
                                                {true, false, false, false},
                                                {false, true, true, false},
                                                {true, true, false, true},
                                                {true, true, true, true}};

TEST(ContactSets, EveryFormulationSolvesWithZeroToFourWheels) {
  const wbc::Model& model = Robot().model;
  const Eigen::VectorXd tau_max = model.JointEffortLimits();
  const double mu = Robot().config.controller.friction_mu / std::sqrt(2.0);
  const double fz_min = Robot().config.controller.normal_force_min_n;
  for (const wbc::Formulation f : kAll) {
    wbc::Controller controller(model, StackSetup(f, 4));
    std::mt19937 rng(11);
    for (const auto& contacts : kContactSets) {
      Case c = MakeCase(controller, &rng, 0.6, 0.0, 0.0);
      c.state.wheel_in_contact = contacts;
      int count = 0;
      for (bool in : contacts) count += in ? 1 : 0;
      controller.Reset();
      wbc::ControllerOutput out = controller.MakeOutput();
      for (int tick = 0; tick < 3; ++tick) {
        ASSERT_EQ(controller.Update(c.state, c.ref, &out), wbc::ControllerStatus::kOk)
            << wbc::ToString(f) << ", " << count << " wheels: " << wbc::qp::ToString(out.qp_status);
      }
      EXPECT_TRUE(out.tau.allFinite());
      EXPECT_TRUE((out.tau.cwiseAbs().array() <= tau_max.array() * (1 + 1e-9)).all());
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3d F = out.contact_force.segment<3>(3 * k);
        if (!contacts[static_cast<std::size_t>(k)]) {
          EXPECT_EQ(F.norm(), 0.0);
          continue;
        }
        // The contact frame is (t, b, u) with u the ground normal z; t, b span the ground.
        const double fz = F.z();
        const double ft = std::hypot(F.x(), F.y());
        EXPECT_GE(fz, fz_min - 1e-6) << wbc::ToString(f) << " wheel " << k;
        EXPECT_LE(ft, std::sqrt(2.0) * mu * fz + 1e-6) << wbc::ToString(f) << " wheel " << k;
      }
    }
  }
}

TEST(InconsistentReference, TheAnswerIsTheLeastSquaresCompromise) {
  // Wheels at 3 rad/s (0.3 m/s of rolling) while the CoM is held where it is: the wheels' task
  // and the CoM's disagree. Every formulation must return a torque, 200 ticks in a row.
  const wbc::Model& model = Robot().model;
  for (const wbc::Formulation f : kAll) {
    wbc::Controller controller(model, StackSetup(f, 4));
    std::mt19937 rng(5);
    Case c = MakeCase(controller, &rng, 0.6, 0.0, 0.0);
    c.ref.p_WE.setZero();  // and an end-effector target far away: a third disagreement
    c.ref.qd_wheel.setConstant(3.0);
    c.ref.v_WG.setZero();
    std::normal_distribution<double> noise(0.0, 1e-3);
    wbc::ControllerOutput out = controller.MakeOutput();
    int failures = 0;
    double wheel_error = 0.0;  // of the last tick [rad/s^2]
    for (int tick = 0; tick < 200; ++tick) {
      for (int i = 0; i < model.nv(); ++i) c.state.v(i) = noise(rng);
      if (controller.Update(c.state, c.ref, &out) != wbc::ControllerStatus::kOk) ++failures;
      wheel_error = out.task_error.segment<4>(controller.task_row(1)).norm();
    }
    EXPECT_EQ(failures, 0) << wbc::ToString(f);
    EXPECT_TRUE(out.tau.allFinite()) << wbc::ToString(f);
    std::printf("%s: wheel acceleration error %.3g rad/s^2, CoM %.3g m/s^2\n", wbc::ToString(f),
                wheel_error, out.task_error.segment<3>(3).norm());
  }
}

}  // namespace
