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

}  // namespace
