// LcmBridge on LCM's in-process memq provider (no network): the journal line for the
// backend's frames that did not decode, from the snapshot's health report (the wording and the
// rate limit: hal_warnings_test). The LCM traffic itself is tested end to end
// (daemon_e2e_test, over udpm in a private network namespace).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "daemon/config/config.h"
#include "daemon/lcm_bridge.h"

namespace wbcd {
namespace {

class LcmBridgeTest : public ::testing::Test {
 protected:
  LcmBridgeTest()
      : robot_(LoadConfigAndModel(WBCD_SOURCE_DIR "/config/wbcd.yaml", nullptr,
                                  {"lcm.url=memq://", "lcm.state_url=memq://"})) {
    AcceptedReference prototype;
    prototype.ref.posture = robot_.config.robot.nominal_posture;
    channels_ = std::make_unique<DaemonChannels>(prototype);
  }
  // A snapshot at `t_us` whose device 1 has had `bad` frames that did not decode.
  void Push(std::int64_t t_us, std::int64_t bad) {
    TickSnapshot s;
    s.monotonic_us = t_us;
    s.health.num_devices = 2;
    s.health.devices[1].bad_frames = bad;
    s.health.devices[1].last_bad_frame_id = 0x182;
    s.health.devices[1].last_bad_frame_len = 3;
    ASSERT_TRUE(channels_->snapshots.TryPush(s));
  }
  // Runs the bridge over what was pushed; returns its stderr.
  std::string RunBridge() {
    channels_->loop_done.store(true);
    LcmBridge bridge(robot_.config, channels_.get());
    bridge.SetBackendNames({"lf_wheel", "lf_haa"}, {"leg_lf:can0"});
    ::testing::internal::CaptureStderr();
    bridge.Run();
    return ::testing::internal::GetCapturedStderr();
  }
  LoadedRobot robot_;
  std::unique_ptr<DaemonChannels> channels_;
};

TEST_F(LcmBridgeTest, NamesTheDeviceAndIdOfFramesThatDidNotDecode) {
  Push(1'000'000, 0);
  Push(1'001'000, 3);
  const std::string err = RunBridge();
  EXPECT_NE(err.find("wbcd: hal: lf_haa: 3 frame(s) that did not decode (dropped), 3 since "
                     "start; the latest id 0x182, 3 bytes"),
            std::string::npos)
      << err;
  EXPECT_EQ(err.find("lf_wheel"), std::string::npos) << err;
}

}  // namespace
}  // namespace wbcd
