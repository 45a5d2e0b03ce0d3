// HalWarnings: the journal lines for CAN frames the backend could not use and for node resets,
// named by device or bus (and for bad frames the latest id), at most once a period.
#include "daemon/hal_warnings.h"

#include <gtest/gtest.h>

namespace wbcd {
namespace {

hal::HealthReport Report(std::int64_t bad_of_device_1) {
  hal::HealthReport r;
  r.num_devices = 2;
  r.devices[1].bad_frames = bad_of_device_1;
  r.devices[1].last_bad_frame_id = 0x182;
  r.devices[1].last_bad_frame_len = 3;
  r.num_buses = 1;
  return r;
}

TEST(HalWarnings, NamesTheDeviceTheCountAndTheLatestId) {
  HalWarnings w({"lf_wheel", "lf_haa"}, {"leg_lf:can0"});
  EXPECT_TRUE(w.Update(Report(0), 0).empty());
  const std::vector<std::string> lines = w.Update(Report(3), 1000);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0],
            "lf_haa: 3 frame(s) that did not decode (dropped), 3 since start; the latest id "
            "0x182, 3 bytes");
}

TEST(HalWarnings, SaysANodeResetNeedsARestart) {
  HalWarnings w({"lf_wheel", "lf_haa"}, {"leg_lf:can0"});
  hal::HealthReport r = Report(0);
  r.devices[0].resets = 1;
  const std::vector<std::string> lines = w.Update(r, 0);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0],
            "lf_wheel: 1 reset(s) after operational: its configuration is lost, it stays "
            "pre-operational until wbcd is restarted, 1 since start");
  EXPECT_TRUE(w.Update(r, 2'000'000).empty());  // told once
}

TEST(HalWarnings, NamesTheBusOfKernelDropsAndUnusableReads) {
  HalWarnings w({"lf_wheel", "lf_haa"}, {"leg_lf:can0"});
  hal::HealthReport r = Report(0);
  r.buses[0].rx_dropped = 5;
  r.buses[0].bad_frames = 2;
  const std::vector<std::string> lines = w.Update(r, 0);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0],
            "leg_lf:can0: 5 frame(s) dropped by the kernel's receive queue (SO_RXQ_OVFL), 5 "
            "since start");
  EXPECT_EQ(lines[1],
            "leg_lf:can0: 2 read(s) that were not a frame of any node (dropped), 2 since start");
}

TEST(HalWarnings, AtMostOncePerPeriodWithTheCountInBetween) {
  HalWarnings w({"lf_wheel", "lf_haa"}, {"leg_lf:can0"}, 1'000'000);
  std::vector<std::string> all;
  // A node sending a bad frame every 1 ms tick for 1.5 s.
  for (int k = 0; k < 1500; ++k) {
    for (std::string& line : w.Update(Report(k + 1), k * 1000)) all.push_back(line);
  }
  ASSERT_EQ(all.size(), 2u);
  EXPECT_NE(all[0].find("lf_haa: 1 frame(s)"), std::string::npos) << all[0];
  EXPECT_NE(all[1].find("lf_haa: 1000 frame(s) that did not decode (dropped), 1001 since start"),
            std::string::npos)
      << all[1];
}

TEST(HalWarnings, NothingForRowsWithoutANameOrBeyondTheReport) {
  HalWarnings w({"lf_wheel"});
  EXPECT_TRUE(w.Update(Report(5), 0).empty());  // device 1 has no name, bus 0 none either
  hal::HealthReport r = Report(0);
  r.num_devices = 0;
  r.devices[0].bad_frames = 9;  // beyond num_devices
  EXPECT_TRUE(w.Update(r, 0).empty());
}

}  // namespace
}  // namespace wbcd
