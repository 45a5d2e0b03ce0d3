// wbcd-status's view (tools/status/status_view.h) fed with messages: the faults with their node
// and bus, the mode line, the marks near a limit, the tick-time percentiles and the JSON.
#include "tools/status/status_view.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace wbcd::status {
namespace {

constexpr std::int64_t kNow = 100'000'000;  // [us]

RobotInfo TwoJoints() {
  RobotInfo r;
  r.names = {"lf_haa", "lf_wheel"};
  r.lower = {-0.75, -INFINITY};
  r.upper = {0.75, INFINITY};
  r.velocity = {10.0, 30.0};
  r.effort = {160.0, 40.0};
  r.device_bus = {{"lf_haa", "leg_lf"}};
  return r;
}

// A drive fault on the CAN backend: the daemon damps, one node in fault, one bus off.
StatusInputs DriveFault() {
  StatusInputs in;
  wbc_status_t s{};
  s.tick = 5000;
  s.utime = kNow;
  s.mode = wbc_status_t::MODE_DAMPING;
  s.previous_mode = wbc_status_t::MODE_ACTIVE;
  s.reason = wbc_status_t::REASON_DRIVE_FAULT;
  s.transitions = 3;
  s.transition_utime = kNow - 1'500'000;
  s.transition_tick = 3500;
  s.reason_text = "ACTIVE -> DAMPING: drive_fault: node lf_haa on leg_lf (error code 0x2310)";
  s.references_accepted = 1234;
  s.num_tasks = 0;
  in.OnStatus(s, kNow);
  hal_status_t h{};
  h.num_devices = 2;
  h.device_name = {"lf_haa", "imu"};
  h.device_state = {hal_status_t::DEVICE_FAULT, hal_status_t::DEVICE_ENABLED};
  h.device_error_code = {0x2310, 0};
  h.device_age_us = {0, 0};
  h.device_timeouts = {0, 0};
  h.device_emcy_count = {1, 0};
  h.device_rx_frames = {10, 10};
  h.device_bad_frames = {0, 0};
  h.device_resets = {0, 0};
  h.num_buses = 2;
  h.bus_name = {"leg_lf", "leg_rf"};
  h.bus_state = {hal_status_t::BUS_ERROR_ACTIVE, hal_status_t::BUS_OFF};
  h.bus_rx_frames = {100, 50};
  h.bus_tx_frames = {100, 50};
  h.bus_error_frames = {0, 7};
  h.bus_tx_dropped = {0, 0};
  h.bus_rx_dropped = {0, 0};
  h.bus_bad_frames = {0, 0};
  h.bus_load = {0.5, 0.4};
  in.OnHal(h, kNow);
  robot_state_t r{};
  r.q[0] = 0.74;  // 99 % of lf_haa's half range
  r.qd[1] = 3.0;  // 10 % of the wheel's rate limit
  r.tau_commanded[0] = 20.0;
  in.OnState(r, kNow);
  return in;
}

TEST(StatusView, FaultsNameTheNodeAndItsBus) {
  const std::vector<std::string> f = Faults(DriveFault(), TwoJoints());
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0], "ACTIVE -> DAMPING: drive_fault: node lf_haa on leg_lf (error code 0x2310)");
  EXPECT_EQ(f[1], "device lf_haa on bus leg_lf: FAULT, error code 0x2310, 0 timeouts, 1 EMCY");
  EXPECT_EQ(f[2], "bus leg_rf: BUS_OFF, 7 error frames");
}

TEST(StatusView, AnOperatorsRequestIsNoFault) {
  StatusInputs in;
  wbc_status_t s{};
  s.mode = wbc_status_t::MODE_ESTOP;
  s.reason = wbc_status_t::REASON_COMMAND_ESTOP;
  s.transitions = 2;
  s.reason_text = "ACTIVE -> ESTOP: command_estop";
  in.OnStatus(s, kNow);
  EXPECT_TRUE(Faults(in, TwoJoints()).empty());
  EXPECT_NE(FormatText(in, TwoJoints(), "memq://", kNow, 0).find("\nfaults    none\n"),
            std::string::npos);
}

TEST(StatusView, ThePageShowsModeCountersAndMarksNearALimit) {
  const std::string page = FormatText(DriveFault(), TwoJoints(), "udpm://x", kNow, 0);
  EXPECT_NE(page.find("\nmode      DAMPING since 1.5 s (tick 3500), 3 transitions; last: ACTIVE "
                      "-> DAMPING: drive_fault"),
            std::string::npos)
      << page;
  EXPECT_NE(page.find("accepted 1234,"), std::string::npos) << page;
  EXPECT_NE(page.find("\nbus leg_rf   BUS_OFF"), std::string::npos) << page;
  EXPECT_NE(page.find("\nlf_haa         0.740!"), std::string::npos) << page;  // near its range
  EXPECT_NE(page.find("\nlf_wheel       0.000 "), std::string::npos) << page;  // no mark
  // A narrow terminal cuts the lines, never wraps them.
  const std::string narrow = FormatText(DriveFault(), TwoJoints(), "udpm://x", kNow, 40);
  for (std::size_t start = 0, end; (end = narrow.find('\n', start)) != std::string::npos;
       start = end + 1) {
    EXPECT_LE(end - start, 40u);
  }
}

TEST(StatusView, TickTimePercentilesOverTheLastTenSeconds) {
  StatusInputs in;
  EXPECT_TRUE(std::isnan(in.TickTimePercentile(0.5)));
  wbc_status_t s{};
  s.tick_time_us = 5000.0;  // 20 s ago: outside the window once the others come
  in.OnStatus(s, kNow - 20'000'000);
  for (int k = 1; k <= 100; ++k) {
    s.tick_time_us = k;
    in.OnStatus(s, kNow - 100 + k);
  }
  EXPECT_DOUBLE_EQ(in.TickTimePercentile(0.5), 50.0);
  EXPECT_DOUBLE_EQ(in.TickTimePercentile(0.99), 99.0);
  EXPECT_DOUBLE_EQ(in.TickTimePercentile(1.0), 100.0);
}

TEST(StatusView, JsonHoldsTheSameFacts) {
  const nlohmann::json j = ToJson(DriveFault(), TwoJoints(), kNow);
  EXPECT_EQ(j["mode"], "DAMPING");
  EXPECT_EQ(j["previous_mode"], "ACTIVE");
  EXPECT_EQ(j["faults"].size(), 3u);
  EXPECT_EQ(j["reference"]["accepted"], 1234);
  EXPECT_EQ(j["buses"][1]["state"], "BUS_OFF");
  EXPECT_EQ(j["joints"][0]["name"], "lf_haa");
  EXPECT_DOUBLE_EQ(j["joints"][0]["q"].get<double>(), 0.74);
}

}  // namespace
}  // namespace wbcd::status
