// SocketCanBus on a real kernel. WBCD_TEST_CAN_INTERFACE names a vcan that is up (the VM test
// sets it; docs/can.md); WBCD_TEST_CANFD_INTERFACE one with MTU 72. Without them only the
// start-up errors are checked (this development kernel has no CAN: every open fails, and the
// message must say which interface and why).
#include <gtest/gtest.h>

#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "hal/can/error_frame.h"
#include "hal/can/socketcan_bus.h"

namespace hal::can {
namespace {

std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v == nullptr ? "" : v;
}

std::int64_t MonotonicUs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1000000LL + t.tv_nsec / 1000;
}

SocketCanOptions On(const std::string& iface) {
  SocketCanOptions o;
  o.interface = iface;
  return o;
}

SocketCanOptions WithIds(const std::string& iface, std::vector<std::uint32_t> ids) {
  SocketCanOptions o = On(iface);
  o.accept_ids = std::move(ids);
  return o;
}

SocketCanOptions WithErrors(const std::string& iface, bool errors) {
  SocketCanOptions o = On(iface);
  o.receive_errors = errors;
  return o;
}

SocketCanOptions Fd(const std::string& iface) {
  SocketCanOptions o = On(iface);
  o.fd = true;
  return o;
}

// Polls `bus` for up to 100 ms.
bool ReceiveWithin(SocketCanBus& bus, Frame* frame) {
  const std::int64_t end = MonotonicUs() + 100000;
  while (MonotonicUs() < end) {
    const ReceiveStatus s = bus.Receive(frame);
    if (s == ReceiveStatus::kFrame) return true;
    if (s == ReceiveStatus::kError) return false;
  }
  return false;
}

TEST(SocketCanOpenTest, MissingInterfaceIsNamedInTheError) {
  try {
    SocketCanBus bus(On("wbcdnone0"));
    FAIL() << "opened a non-existent interface";
  } catch (const CanOpenError& e) {
    EXPECT_NE(std::string(e.what()).find("wbcdnone0"), std::string::npos) << e.what();
  }
}

TEST(SocketCanOpenTest, BadInterfaceNameIsRefused) {
  EXPECT_THROW(SocketCanBus(On("")), CanOpenError);
  EXPECT_THROW(SocketCanBus(On("a-name-much-longer-than-ifnamsiz")), CanOpenError);
}

class VcanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    iface_ = Env("WBCD_TEST_CAN_INTERFACE");
    if (iface_.empty()) GTEST_SKIP() << "WBCD_TEST_CAN_INTERFACE not set (runs in test/vcan_vm)";
  }
  std::string iface_;
};

TEST_F(VcanTest, FrameRoundTripWithKernelTimestamp) {
  SocketCanBus rx(On(iface_));
  SocketCanBus tx(On(iface_));
  Frame f;
  f.id = 0x181;
  f.len = 8;
  for (int i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(0xA0 + i);
  const std::int64_t before = MonotonicUs();
  ASSERT_EQ(tx.Send(f), SendStatus::kOk);
  Frame got;
  ASSERT_TRUE(ReceiveWithin(rx, &got));
  EXPECT_EQ(got.id, 0x181u);
  EXPECT_EQ(got.len, 8);
  EXPECT_EQ(got.data[7], 0xA7);
  EXPECT_FALSE(got.error);
  // The kernel's receive stamp, converted to CLOCK_MONOTONIC, lies between send and now.
  EXPECT_GE(got.stamp_us, before - 1000);
  EXPECT_LE(got.stamp_us, MonotonicUs() + 1000);
  EXPECT_EQ(tx.counters().tx_frames, 1);
  EXPECT_EQ(rx.counters().rx_frames, 1);
}

TEST_F(VcanTest, ExactIdFiltersDropOtherIds) {
  SocketCanBus rx(WithIds(iface_, {0x281}));
  SocketCanBus tx(On(iface_));
  Frame other;
  other.id = 0x282;
  other.len = 1;
  Frame mine = other;
  mine.id = 0x281;
  Frame rtr = mine;
  rtr.rtr = true;
  rtr.len = 0;
  ASSERT_EQ(tx.Send(other), SendStatus::kOk);
  ASSERT_EQ(tx.Send(rtr), SendStatus::kOk);  // same id, but a remote frame: filtered
  ASSERT_EQ(tx.Send(mine), SendStatus::kOk);
  Frame got;
  ASSERT_TRUE(ReceiveWithin(rx, &got));
  EXPECT_EQ(got.id, 0x281u);
  EXPECT_FALSE(got.rtr);
  EXPECT_EQ(rx.Receive(&got), ReceiveStatus::kEmpty);
}

TEST_F(VcanTest, InjectedErrorFramesReachOnlyErrorListeners) {
  SocketCanBus listener(WithErrors(iface_, true));
  SocketCanBus deaf(WithErrors(iface_, false));
  SocketCanBus rig(On(iface_));
  ASSERT_EQ(rig.InjectErrorFrame(MakeBusOffErrorFrame()), SendStatus::kOk);
  Frame got;
  ASSERT_TRUE(ReceiveWithin(listener, &got));
  ErrorFrameInfo info;
  ASSERT_TRUE(DecodeErrorFrame(got, &info));
  EXPECT_TRUE(info.bus_off);
  EXPECT_EQ(listener.counters().error_frames, 1);
  EXPECT_EQ(deaf.Receive(&got), ReceiveStatus::kEmpty);
}

TEST_F(VcanTest, ClassicSocketRefusesFdFrames) {
  SocketCanBus tx(On(iface_));
  Frame f;
  f.id = 0x100;
  f.fd = true;
  f.len = 12;
  EXPECT_EQ(tx.Send(f), SendStatus::kInvalid);
}

TEST(VcanFdTest, FdFramesWithBitRateSwitch) {
  const std::string iface = Env("WBCD_TEST_CANFD_INTERFACE");
  if (iface.empty()) GTEST_SKIP() << "WBCD_TEST_CANFD_INTERFACE not set (runs in test/vcan_vm)";
  SocketCanBus rx(Fd(iface));
  SocketCanBus tx(Fd(iface));
  Frame f;
  f.id = 0x1A1;
  f.fd = true;
  f.brs = true;
  f.len = 24;
  f.data[23] = 0x5A;
  ASSERT_EQ(tx.Send(f), SendStatus::kOk);
  Frame got;
  ASSERT_TRUE(ReceiveWithin(rx, &got));
  EXPECT_TRUE(got.fd);
  EXPECT_TRUE(got.brs);
  EXPECT_EQ(got.len, 24);
  EXPECT_EQ(got.data[23], 0x5A);
}

TEST(VcanFdTest, FdOnAClassicMtuInterfaceIsRefusedAtOpen) {
  const std::string iface = Env("WBCD_TEST_CAN_INTERFACE");
  if (iface.empty()) GTEST_SKIP() << "WBCD_TEST_CAN_INTERFACE not set (runs in test/vcan_vm)";
  try {
    SocketCanBus bus(Fd(iface));
    FAIL() << "CAN FD accepted on an MTU-16 interface";
  } catch (const CanOpenError& e) {
    EXPECT_NE(std::string(e.what()).find("mtu 72"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hal::can
