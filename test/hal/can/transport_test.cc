// The transport layer without a kernel: the in-memory bus, error-frame decoding and the
// bus-load budget (hal/can).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <utility>

#include "hal/can/bus_load.h"
#include "hal/can/error_frame.h"
#include "hal/can/memory_bus.h"
#include "hal/can/unique_fd.h"

namespace hal::can {
namespace {

Frame Data(std::uint32_t id, std::uint8_t len) {
  Frame f;
  f.id = id;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(i + 1);
  return f;
}

TEST(MemoryBusTest, DeliversToOthersNotToSender) {
  MemoryBusNetwork net;
  MemoryEndpoint* a = net.AddEndpoint();
  MemoryEndpoint* b = net.AddEndpoint();
  net.set_now_us(1234);
  ASSERT_EQ(a->Send(Data(0x181, 8)), SendStatus::kOk);
  Frame got;
  EXPECT_EQ(a->Receive(&got), ReceiveStatus::kEmpty);
  ASSERT_EQ(b->Receive(&got), ReceiveStatus::kFrame);
  EXPECT_EQ(got.id, 0x181u);
  EXPECT_EQ(got.len, 8);
  EXPECT_EQ(got.data[7], 8);
  EXPECT_EQ(got.stamp_us, 1234);
  EXPECT_EQ(a->counters().tx_frames, 1);
  EXPECT_EQ(b->counters().rx_frames, 1);
}

TEST(MemoryBusTest, ExactIdFilter) {
  MemoryBusNetwork net;
  MemoryEndpoint* a = net.AddEndpoint();
  MemoryEndpointOptions o;
  o.accept_ids = {0x181, 0x701};
  MemoryEndpoint* b = net.AddEndpoint(o);
  a->Send(Data(0x182, 2));
  a->Send(Data(0x701, 1));
  Frame got;
  ASSERT_EQ(b->Receive(&got), ReceiveStatus::kFrame);
  EXPECT_EQ(got.id, 0x701u);
  EXPECT_EQ(b->Receive(&got), ReceiveStatus::kEmpty);
}

TEST(MemoryBusTest, RejectsInvalidFrames) {
  MemoryBusNetwork net;
  MemoryEndpoint* a = net.AddEndpoint();
  EXPECT_EQ(a->Send(Data(0x800, 1)), SendStatus::kInvalid);  // beyond 11 bits
  Frame long_classic = Data(0x100, 8);
  long_classic.len = 12;
  EXPECT_EQ(a->Send(long_classic), SendStatus::kInvalid);
  Frame fd = Data(0x100, 8);
  fd.fd = true;
  EXPECT_EQ(a->Send(fd), SendStatus::kInvalid);  // not an FD endpoint
  EXPECT_EQ(a->counters().tx_frames, 0);
}

TEST(MemoryBusTest, FullQueueCountsDropsAndOverflow) {
  MemoryBusNetwork net;
  MemoryEndpoint* a = net.AddEndpoint();
  MemoryEndpointOptions o;
  o.rx_capacity = 2;
  MemoryEndpoint* b = net.AddEndpoint(o);
  for (int i = 0; i < 5; ++i) a->Send(Data(0x181, 1));
  EXPECT_EQ(b->pending(), 2u);
  EXPECT_EQ(b->counters().rx_overflow, 3);
  a->set_tx_blocked(true);
  EXPECT_EQ(a->Send(Data(0x181, 1)), SendStatus::kDropped);
  EXPECT_EQ(a->counters().tx_dropped, 1);
  a->set_down(true);
  EXPECT_EQ(a->Send(Data(0x181, 1)), SendStatus::kDown);
}

TEST(MemoryBusTest, FdFramesBetweenFdEndpoints) {
  MemoryBusNetwork net;
  MemoryEndpointOptions o;
  o.fd = true;
  MemoryEndpoint* a = net.AddEndpoint(o);
  MemoryEndpoint* b = net.AddEndpoint(o);
  MemoryEndpoint* classic = net.AddEndpoint();
  Frame f = Data(0x181, 8);
  f.fd = true;
  f.len = 12;
  ASSERT_EQ(a->Send(f), SendStatus::kOk);
  Frame got;
  ASSERT_EQ(b->Receive(&got), ReceiveStatus::kFrame);
  EXPECT_TRUE(got.fd);
  EXPECT_EQ(got.len, 12);
  EXPECT_EQ(classic->Receive(&got), ReceiveStatus::kEmpty);
}

TEST(ErrorFrameTest, BusOffSticksUntilRestart) {
  ErrorFrameInfo info;
  ASSERT_TRUE(DecodeErrorFrame(MakeBusOffErrorFrame(), &info));
  EXPECT_TRUE(info.bus_off);
  BusState s = NextBusState(BusState::kErrorActive, info);
  EXPECT_EQ(s, BusState::kBusOff);
  ASSERT_TRUE(DecodeErrorFrame(MakeControllerErrorFrame(true), &info));
  EXPECT_TRUE(info.error_passive);
  EXPECT_EQ(NextBusState(s, info), BusState::kBusOff);  // passive does not end bus-off
  ASSERT_TRUE(DecodeErrorFrame(MakeRestartedErrorFrame(), &info));
  EXPECT_TRUE(info.restarted);
  EXPECT_EQ(NextBusState(s, info), BusState::kErrorActive);
}

TEST(ErrorFrameTest, PassiveAndBackToActive) {
  ErrorFrameInfo info;
  ASSERT_TRUE(DecodeErrorFrame(MakeControllerErrorFrame(true), &info));
  EXPECT_EQ(NextBusState(BusState::kErrorActive, info), BusState::kErrorPassive);
  ASSERT_TRUE(DecodeErrorFrame(MakeControllerErrorFrame(false), &info));
  EXPECT_TRUE(info.back_to_active);
  EXPECT_EQ(NextBusState(BusState::kErrorPassive, info), BusState::kErrorActive);
}

TEST(ErrorFrameTest, MalformedErrorFramesAreRejected) {
  ErrorFrameInfo info;
  info.tx_errors = 77;
  Frame short_frame = MakeBusOffErrorFrame();
  short_frame.len = 4;
  EXPECT_FALSE(DecodeErrorFrame(short_frame, &info));
  EXPECT_FALSE(DecodeErrorFrame(Data(0x40, 8), &info));  // a data frame, not an error frame
  EXPECT_EQ(info.tx_errors, 77);                         // untouched
}

TEST(ErrorFrameTest, ErrorCountersDecoded) {
  Frame f = MakeControllerErrorFrame(true);
  f.id |= 0x200;  // CAN_ERR_CNT
  f.data[6] = 130;
  f.data[7] = 5;
  ErrorFrameInfo info;
  ASSERT_TRUE(DecodeErrorFrame(f, &info));
  EXPECT_TRUE(info.counters_valid);
  EXPECT_EQ(info.tx_errors, 130);
  EXPECT_EQ(info.rx_errors, 5);
}

TEST(BusLoadTest, ClassicFrameBitsMatchTheStandard) {
  // docs/can.md, "Bus load": 47 + 8n bits before stuffing; worst-case stuffing on top.
  EXPECT_EQ(ClassicFrameBits(0, false), 47 + 33 / 4);
  EXPECT_EQ(ClassicFrameBits(8, false), 111 + 97 / 4);
  EXPECT_EQ(ClassicFrameBits(8, true), 131 + 117 / 4);
  EXPECT_NEAR(FrameTimeS({8, false, false}, {1e6, 0}), 135e-6, 1e-12);
}

TEST(BusLoadTest, FdWithBitRateSwitchIsShorterThanWithout) {
  const FrameShape f{8, true, false};
  const double slow = FrameTimeS(f, {1e6, 0});
  const double fast = FrameTimeS(f, {1e6, 5e6});
  EXPECT_LT(fast, slow);
  // Arbitration and tail stay at 1 Mbit/s: at least 29 bit times.
  EXPECT_GT(fast, 29e-6);
}

TEST(BusLoadTest, LoadIsTheSumOverThePeriod) {
  // One CiA 402 drive at 1 kHz on 1 Mbit/s (docs/can.md, "Bus load"): SYNC, a 4-byte RPDO, an
  // 8-byte and a 4-byte TPDO: about 300 bits, 30 % of the period with stuffing.
  const std::vector<FrameShape> cycle = {
      {0, false, false}, {4, false, false}, {8, false, false}, {4, false, false}};
  const double load = BusLoad(cycle, 1e-3, {1e6, 0});
  EXPECT_NEAR(load, (55 + 2 * (79 + 65 / 4) + 135) * 1e-6 / 1e-3, 1e-9);
  EXPECT_NEAR(BusLoad(cycle, 2e-3, {1e6, 0}), load / 2, 1e-12);
}

}  // namespace
}  // namespace hal::can

// The socket of SocketCanBus is a UniqueFd: closed when its owner goes, including when the
// bus's constructor throws after socket() (hal/can/socketcan_bus.cc).
TEST(UniqueFdTest, ClosesOnDestructionAndMovesOwnership) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  close(fds[1]);
  {
    hal::can::UniqueFd a(fds[0]);
    EXPECT_TRUE(a.valid());
    hal::can::UniqueFd b(std::move(a));
    EXPECT_FALSE(a.valid());  // NOLINT(bugprone-use-after-move): moved-from holds -1
    EXPECT_EQ(b.get(), fds[0]);
    EXPECT_NE(fcntl(fds[0], F_GETFD), -1);  // still open: b owns it
  }
  EXPECT_EQ(fcntl(fds[0], F_GETFD), -1);  // closed with b
  EXPECT_EQ(errno, EBADF);
}
