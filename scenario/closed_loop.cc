#include "scenario/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "estimation/state_from_sensors.h"
#include "estimation/state_prediction.h"
#include "wbc/controller/reference_extrapolation.h"
#include "wbc/controller/tasks.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/errors.h"

namespace wbcd::sim {
namespace {

double HostSeconds() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The setup with a host clock for the controller's QP budget and stage times only when asked
// for (host_timing): a lockstep run reads no host clock, so the same scenario gives the same
// numbers on any machine under any load (docs/simulation.md, "Determinism"). Without a clock the
// QP is bounded by its iteration limit alone.
ClosedLoopSetup WithClock(ClosedLoopSetup setup) {
  if (setup.host_timing && setup.controller.clock == nullptr) {
    setup.controller.clock = &HostSeconds;
  }
  return setup;
}

}  // namespace

Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& R) noexcept {
  return Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
                         std::atan2(R(1, 0), R(0, 0)));
}

ClosedLoop::ClosedLoop(const wbc::Model& model, const ClosedLoopSetup& setup)
    : model_(model),
      setup_(WithClock(setup)),
      controller_(model, setup_.controller),
      backend_(model, setup_.backend),
      ws_(model) {
  if (!(setup_.drive.accel_m_s2 > 0.0)) throw wbc::ConfigError("drive: accel_m_s2 must be > 0");
  const double dt = setup_.controller.control_period_s;
  if (!(setup_.planner_period_s >= 0.0) || !std::isfinite(setup_.planner_period_s)) {
    throw wbc::ConfigError("ClosedLoop: planner_period_s must be >= 0");
  }
  if (setup_.planner_period_s > 0.0) {
    planner_ticks_ = std::llround(setup_.planner_period_s / dt);
    if (planner_ticks_ < 1 ||
        std::abs(static_cast<double>(planner_ticks_) * dt - setup_.planner_period_s) > 1e-9) {
      throw wbc::ConfigError(
          "ClosedLoop: planner_period_s " + std::to_string(setup_.planner_period_s) +
          " s is not a whole number of control periods (" + std::to_string(dt) + " s)");
    }
  }
  if (setup_.backend.initial_q.size() != model.nq()) {
    throw wbc::ConfigError("ClosedLoop: initial_q must have nq entries");
  }
  ee_frame_ = model.FindFrame(setup_.controller.end_effector_frame);
  if (ee_frame_ < 0) {
    throw wbc::ConfigError("ClosedLoop: no frame " + setup_.controller.end_effector_frame);
  }
  for (int i = 0; i < kNumWheels; ++i) {
    const std::string& name = setup_.controller.wheel_joints[static_cast<std::size_t>(i)];
    const int body = model.FindJoint(name);
    if (body < 0) throw wbc::ConfigError("ClosedLoop: no wheel joint " + name);
    wheel_q_index_[static_cast<std::size_t>(i)] =
        model.bodies()[static_cast<std::size_t>(body)].q_index;
  }

  // The mission starts from the initial configuration.
  const Eigen::VectorXd& q0 = setup_.backend.initial_q;
  planner::MissionStart start;
  start.p_WG0 = wbc::ComputeCenterOfMass(model, q0, wbc::BodySubset::kQuadruped, &ws_);
  wbc::ForwardKinematics(model, q0, &ws_);
  const wbc::RigidTransform X_WE0 = wbc::FramePose(model, ws_, ee_frame_);
  start.X_WE0 = planner::Pose{X_WE0.translation(), Eigen::Quaterniond(X_WE0.rotation())};
  for (int i = 0; i < kNumWheels; ++i)
    start.q_wheel0(i) = q0(wheel_q_index_[static_cast<std::size_t>(i)]);
  start.posture = setup_.nominal_posture;
  start.wheel_radius_m = setup_.controller.wheel_radius_m;
  start.end_effector_frame = setup_.controller.end_effector_frame;
  planner::Path path;
  path.drive = setup_.drive;
  path.p_WB0 = q0.head<3>();
  const planner::Pose ee0_rel{start.X_WE0.p - path.p_WB0, start.X_WE0.R};
  std::unique_ptr<planner::EndEffectorPlan> plan =
      setup_.arm_plan ? setup_.arm_plan(path, ee0_rel)
                      : std::make_unique<planner::HoldPlan>(path, ee0_rel);
  mission_ = std::make_unique<planner::Mission>(model, path, start, std::move(plan));
  if (setup_.reach_check_s > 0.0) mission_->CheckReach(setup_.reach_check_s);

  tau_max_ = model.JointEffortLimits();
  state_ = controller_.MakeState();
  q_true_ = state_.q;
  v_true_ = state_.v;
  ref_ = controller_.MakeReference();
  sample_ = ref_;
  out_ = controller_.MakeOutput();
  backend_.Configure();
  backend_.Activate();
  sensors_ = backend_.MakeState();
  cmd_ = backend_.MakeCommand();
}

bool ClosedLoop::Step(TickRecord* rec) {
  const double t = backend_.world().time_s();
  const double t0 = HostSeconds();
  if (backend_.Read(0, &sensors_) != hal::IoStatus::kOk) return false;
  // The truth of this read for the record: with the sensor model on, the state the controller
  // sees is not where the robot is (a delayed state would hide a lead of v T).
  backend_.world().GetState(&q_true_, &v_true_);
  estimation::StateFromSensors(sensors_, &state_.q, &state_.v);
  estimation::PredictState(setup_.controller.config.measurement_latency_s, state_.v, &state_.q);
  state_.wheel_in_contact = sensors_.wheel_contact;
  // The hand's contact force as a wrist sensor would give it: the last physics step's.
  state_.hand_force_measured = setup_.hand_force_sensor;
  state_.hand_force_W =
      setup_.hand_force_sensor ? backend_.world().ee_contact().force_W : Eigen::Vector3d::Zero();
  // The planner's sample of this tick, or the last one carried forward by its age.
  if (tick_ % planner_ticks_ == 0) {
    mission_->Reference(t, &sample_);
    sample_t_ = t;
  }
  ++tick_;
  ref_ = sample_;
  if (setup_.extrapolate_reference) wbc::ExtrapolateReference(t - sample_t_, &ref_);
  const double t_update = HostSeconds();
  rec->status = controller_.Update(state_, ref_, &out_);
  rec->controller_s = HostSeconds() - t_update;
  cmd_.joint_torque = out_.tau;
  if (backend_.Write(0, cmd_) != hal::IoStatus::kOk) return false;
  rec->tick_s = HostSeconds() - t0;

  // Truth at the read (ideal sensors: the state the controller saw).
  rec->t_s = t;
  rec->phase = mission_->plan().PhaseAt(t);
  rec->p_WG_ref = ref_.p_WG;
  rec->p_WG = wbc::ComputeCenterOfMass(model_, q_true_, wbc::BodySubset::kQuadruped, &ws_);
  wbc::ForwardKinematics(model_, q_true_, &ws_);
  const wbc::RigidTransform X_WE = wbc::FramePose(model_, ws_, ee_frame_);
  rec->p_WE = X_WE.translation();
  rec->p_WE_ref = ref_.p_WE;
  const Eigen::Matrix3d R_WE_ref = ref_.R_WE.toRotationMatrix();
  rec->ee_rot_err_rad = wbc::RotationError(R_WE_ref, X_WE.rotation()).norm();
  const Eigen::Matrix3d R =
      Eigen::Quaterniond(q_true_(6), q_true_(3), q_true_(4), q_true_(5)).toRotationMatrix();
  const Eigen::Vector3d p_WB = q_true_.head<3>();
  rec->p_BE = R.transpose() * (rec->p_WE - p_WB);
  rec->p_BE_ref = R.transpose() * (rec->p_WE_ref - p_WB);
  rec->rpy_BE = RollPitchYaw(R.transpose() * X_WE.rotation());
  rec->rpy_BE_ref = RollPitchYaw(R.transpose() * R_WE_ref);
  rec->rpy = RollPitchYaw(R);
  rec->base_z_m = p_WB.z();
  rec->tilt_rad = std::acos(std::clamp(R(2, 2), -1.0, 1.0));
  // The angles the wheel task tracked: the planner's flat-ground ones plus the terrain's arc
  // length beyond them (wbc/controller/wheel_terrain.h): what the wheels can roll.
  rec->q_wheel_ref = ref_.q_wheel + controller_.terrain().angle_offset();
  rec->wheels_in_contact = 0;
  for (int i = 0; i < kNumWheels; ++i) {
    const std::size_t w = static_cast<std::size_t>(i);
    rec->q_wheel(i) = q_true_(wheel_q_index_[w]);
    rec->normal_force_n[w] = backend_.world().wheel_contacts()[w].normal_force_n;
    if (sensors_.wheel_contact[w]) ++rec->wheels_in_contact;
  }
  const SimWorld& world = backend_.world();
  rec->door_angle_rad = world.door_angle_rad();
  rec->ee_in_contact = world.ee_contact().in_contact;
  rec->ee_normal_force_n = world.ee_contact().normal_force_n;
  rec->ee_contact_object = static_cast<int>(world.ee_contact().object);
  rec->hand_force_mode = static_cast<int>(ref_.hand_force_mode);
  rec->hand_force_cmd_n = ref_.hand_force_n;
  rec->hand_push_n = ref_.hand_force_mode == wbc::HandForceMode::kNone
                         ? 0.0
                         : -ref_.hand_force_axis_W.normalized().dot(world.ee_contact().force_W);
  rec->torque_clamped = false;
  rec->torque_at_limit = false;
  for (Eigen::Index j = 0; j < out_.tau.size(); ++j) {
    const double limit = tau_max_(j);
    rec->torque_clamped = rec->torque_clamped || std::abs(out_.tau_qp(j)) > limit * (1.0 + 1e-9);
    rec->torque_at_limit = rec->torque_at_limit || std::abs(out_.tau(j)) >= limit * (1.0 - 1e-9);
  }
  rec->qp_status = out_.qp_status;
  rec->qp_iterations = out_.qp_iterations;
  rec->qp_time_s = out_.times.qp;
  rec->wheels_slipping = 0;
  for (int i = 0; i < kNumWheels; ++i) rec->wheels_slipping += controller_.slip().slipping(i);
  return std::isfinite(rec->p_WG.norm()) && std::isfinite(rec->p_WE.norm());
}

}  // namespace wbcd::sim
