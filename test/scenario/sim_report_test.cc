// SimReport's end-effector window (tools/sim/sim_report.h; docs/simulation.md, "Outputs in
// DIR"): the measured contact from the first touch of the plan's object to the last, per phase
// the part inside it; the plan's window without a touch; null when the window holds no tick.
// Synthetic ticks, 10 ms apart: the numbers are known exactly.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "sim_backend/world_objects.h"
#include "tools/sim/sim_report.h"

namespace {

using wbcd::sim::ContactObject;

// 4 s of ticks: phase "approach" before 2 s, "push" after; the hand 0.1 m off its reference
// from 1.0 to 2.5 s (both included) and touching `touched` then, exact elsewhere.
nlohmann::json Report(const std::string& name, ContactObject touched, double stop_s = 4.0) {
  wbcd::sim::ReportSetup setup;
  setup.mission = "door";
  setup.phase_names = {"approach", "push"};
  setup.contact_window = {1.0, 2.0};
  setup.contact_object = static_cast<int>(ContactObject::kDoor);
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("wbcd_sim_report_" + name + "_" + std::to_string(getpid())))
                              .string();
  nlohmann::json j;
  {
    wbcd::sim::SimReport report(dir, setup);
    wbcd::sim::TickRecord r;
    for (int k = 0; k < 400 && k < static_cast<int>(stop_s * 100.0); ++k) {
      r.t_s = k / 100.0;
      r.phase = k < 200 ? 0 : 1;
      const bool on = k >= 100 && k <= 250;
      r.p_WE_ref.setZero();
      r.p_WE = on ? Eigen::Vector3d(0.1, 0.0, 0.0) : Eigen::Vector3d::Zero();
      r.ee_in_contact = on;
      r.ee_contact_object = on ? static_cast<int>(touched) : 0;
      report.Add(r);
    }
    j = nlohmann::json::parse(report.Finish(stop_s, 1.0, 0, "synthetic"));
  }
  std::filesystem::remove_all(dir);
  return j;
}

TEST(SimReportWindow, IsTheMeasuredContactWhenThePlansObjectIsTouched) {
  const nlohmann::json j = Report("door", ContactObject::kDoor);
  EXPECT_EQ(j["ee_rms_window_source"], "contact");
  EXPECT_DOUBLE_EQ(j["ee_rms_window_s"][0].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["ee_rms_window_s"][1].get<double>(), 2.5);  // beyond the plan's 2.0
  EXPECT_NEAR(j["ee_pos_rms_m"].get<double>(), 0.1, 1e-12);
  EXPECT_EQ(j["phases"]["approach"]["contact_ticks"].get<int>(), 100);  // 1.00-1.99 s
  EXPECT_EQ(j["phases"]["push"]["contact_ticks"].get<int>(), 51);       // 2.00-2.50 s
  EXPECT_NEAR(j["phases"]["push"]["contact_ee_pos_rms_m"].get<double>(), 0.1, 1e-12);
  // Over the whole phase: 51 of its 200 ticks are off by 0.1 m.
  EXPECT_NEAR(j["phases"]["push"]["ee_pos_rms_m"].get<double>(), 0.1 * std::sqrt(51.0 / 200.0),
              1e-12);
}

TEST(SimReportWindow, IsThePlansWithoutATouchOfThePlansObject) {
  const nlohmann::json j = Report("ground", ContactObject::kGround);
  EXPECT_EQ(j["ee_rms_window_source"], "plan");
  EXPECT_DOUBLE_EQ(j["ee_rms_window_s"][1].get<double>(), 2.0);
  EXPECT_NEAR(j["ee_pos_rms_m"].get<double>(), 0.1, 1e-12);  // 1.00-1.99 s, all off by 0.1 m
  EXPECT_EQ(j["phases"]["push"]["contact_ticks"].get<int>(), 0);
}

TEST(SimReportWindow, IsNullWhenTheRunStoppedBeforeIt) {
  const nlohmann::json j = Report("fell", ContactObject::kNone, 0.5);
  EXPECT_TRUE(j["ee_pos_rms_m"].is_null()) << j.dump(2);
  EXPECT_TRUE(j["ee_rot_rms_rad"].is_null()) << j.dump(2);
}

// 1 s of a door mission's push, the hand `ee_err_m` off its reference, the door at `door_rad`,
// the base tilted `tilt_rad`, every tick's QP optimal (TickRecord's default).
nlohmann::json DoorTargets(const std::string& name, double ee_err_m, double door_rad,
                           double tilt_rad, bool judge = true, const std::string& mission = "door",
                           const std::string& phase = "push") {
  wbcd::sim::ReportSetup setup;
  setup.mission = mission;
  setup.phase_names = {phase};
  setup.contact_window = {0.0, 1.0};
  setup.contact_object = static_cast<int>(ContactObject::kDoor);
  setup.judge_targets = judge;
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("wbcd_sim_targets_" + name + "_" + std::to_string(getpid())))
                              .string();
  nlohmann::json j;
  {
    wbcd::sim::SimReport report(dir, setup);
    wbcd::sim::TickRecord r;
    for (int k = 0; k < 100; ++k) {
      r.t_s = k / 100.0;
      r.phase = 0;
      r.p_WE_ref.setZero();
      r.p_WE = Eigen::Vector3d(ee_err_m, 0.0, 0.0);
      r.door_angle_rad = door_rad;
      r.tilt_rad = tilt_rad;
      r.base_z_m = 0.5;  // standing (kFallBaseHeightM 0.25)
      report.Add(r);
    }
    j = nlohmann::json::parse(report.Finish(1.0, 1.0, 0, "synthetic"));
  }
  std::filesystem::remove_all(dir);
  return j;
}

// The target named `metric` in summary.json's list.
nlohmann::json Target(const nlohmann::json& j, const std::string& metric) {
  for (const nlohmann::json& t : j["targets"]) {
    if (t["metric"] == metric) return t;
  }
  ADD_FAILURE() << "no target " << metric << " in " << j.dump(2);
  return nlohmann::json::object();
}

TEST(SimReportTargets, AreMetWhenEveryMetricIsWithinItsLimit) {
  const nlohmann::json j = DoorTargets("met", 0.02, 0.7, 0.0);
  ASSERT_TRUE(j.contains("targets")) << j.dump(2);
  EXPECT_TRUE(j["targets_met"].get<bool>()) << j.dump(2);
  EXPECT_EQ(j["targets"].size(), wbcd::sim::MissionTargets("door").size());
  EXPECT_EQ(j["targets"][0]["metric"], "fell");  // reported first
  const nlohmann::json push = Target(j, "phases.push.ee_pos_rms_m");
  EXPECT_NEAR(push["value"].get<double>(), 0.02, 1e-12);
  EXPECT_EQ(push["op"], "<=");
  EXPECT_DOUBLE_EQ(push["limit"].get<double>(), 0.03);
  EXPECT_TRUE(push["met"].get<bool>());
}

TEST(SimReportTargets, NameTheMetricThatMissed) {
  const nlohmann::json low = DoorTargets("low_door", 0.02, 0.5, 0.0);
  EXPECT_FALSE(low["targets_met"].get<bool>()) << low.dump(2);
  EXPECT_FALSE(Target(low, "door_max_angle_rad")["met"].get<bool>());
  EXPECT_TRUE(Target(low, "phases.push.ee_pos_rms_m")["met"].get<bool>());
  const nlohmann::json far = DoorTargets("far_hand", 0.05, 0.7, 0.0);
  EXPECT_FALSE(far["targets_met"].get<bool>());
  EXPECT_FALSE(Target(far, "phases.push.ee_pos_rms_m")["met"].get<bool>());
  // A fall (tilt beyond kFallTiltRad) counts as 1 against 0.
  const nlohmann::json fell = DoorTargets("fell", 0.0, 0.7, 0.6);
  EXPECT_FALSE(fell["targets_met"].get<bool>());
  EXPECT_DOUBLE_EQ(Target(fell, "fell")["value"].get<double>(), 1.0);
  EXPECT_FALSE(Target(fell, "fell")["met"].get<bool>());
}

TEST(SimReportTargets, AMissingMetricIsNotMet) {
  // A door run without a push phase (one that fell before it): the push's error is null.
  const nlohmann::json j = DoorTargets("no_push", 0.0, 0.7, 0.0, true, "door", "reach");
  EXPECT_FALSE(j["targets_met"].get<bool>()) << j.dump(2);
  EXPECT_TRUE(Target(j, "phases.push.ee_pos_rms_m")["value"].is_null());
  EXPECT_FALSE(Target(j, "phases.push.ee_pos_rms_m")["met"].get<bool>());
  // A wall run whose window saw no wall: the fraction 0, missed.
  const nlohmann::json w = DoorTargets("wall", 0.0, 0.0, 0.0, true, "wall");
  EXPECT_FALSE(w["targets_met"].get<bool>()) << w.dump(2);
  EXPECT_FALSE(Target(w, "wall_contact_fraction")["met"].get<bool>());
}

TEST(SimReportTargets, AreLeftOutUnlessAskedForOrWithoutAMissionsTargets) {
  EXPECT_FALSE(DoorTargets("unjudged", 0.0, 0.7, 0.0, false).contains("targets"));
  EXPECT_FALSE(DoorTargets("drive", 0.0, 0.7, 0.0, true, "drive").contains("targets"));
}

}  // namespace

// The hand's force row (docs/controller.md, "Force-regulated hand contact"): the RMS of the
// regulated push's error over the ticks with a regulating row only, the largest push, and the
// sustained one (a 10-tick median: a one-tick impact spike does not count).
TEST(SimReportHandForce, TheRegulatedErrorAndTheSustainedPush) {
  wbcd::sim::ReportSetup setup;
  setup.mission = "wall";
  setup.phase_names = {"wash"};
  setup.judge_targets = true;
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("wbcd_sim_report_force_" + std::to_string(getpid())))
                              .string();
  nlohmann::json j;
  {
    wbcd::sim::SimReport report(dir, setup);
    wbcd::sim::TickRecord r;
    for (int k = 0; k < 300; ++k) {
      r.t_s = k / 1000.0;
      // 100 ticks without a row (a push there does not count), 100 regulating at 5 N with the
      // push alternating 4 and 7 N (errors -1, +2), 100 bounding with one 200 N spike.
      r.hand_force_mode = k < 100 ? 0 : k < 200 ? 1 : 2;
      r.hand_force_cmd_n = 5.0;
      r.hand_push_n = k < 100 ? 50.0 : k < 200 ? (k % 2 == 0 ? 4.0 : 7.0) : (k == 250 ? 200 : 9.0);
      report.Add(r);
    }
    j = nlohmann::json::parse(report.Finish(0.3, 1.0, 0, "synthetic"));
  }
  std::filesystem::remove_all(dir);
  EXPECT_NEAR(j["hand_force_rms_err_n"].get<double>(), std::sqrt(2.5), 1e-12) << j.dump(2);
  EXPECT_EQ(j["hand_force_ticks"].get<int>(), 100);
  EXPECT_DOUBLE_EQ(j["hand_push_max_n"].get<double>(), 200.0);
  EXPECT_DOUBLE_EQ(j["hand_push_sustained_max_n"].get<double>(), 9.0);
  // The wall's targets name both (null without a row: not met).
  bool force = false, rot = false;
  for (const nlohmann::json& t : j["targets"]) {
    force = force || t["metric"] == "hand_force_rms_err_n";
    rot = rot || t["metric"] == "phases.wash.ee_rot_rms_rad";
  }
  EXPECT_TRUE(force && rot) << j.dump(2);
}
