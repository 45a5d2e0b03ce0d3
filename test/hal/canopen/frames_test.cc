// CiA 301 frame layer: COB-IDs, NMT commands, heartbeat, SYNC, EMCY, abort texts.

#include <gtest/gtest.h>

#include <cstring>

#include "hal/canopen/cob_id.h"
#include "hal/canopen/emcy.h"
#include "hal/canopen/nmt.h"
#include "hal/canopen/sdo.h"

namespace hal::canopen {
namespace {

using hal::can::Frame;

TEST(CobIdTest, PredefinedConnectionSet) {
  static_assert(EmcyCobId(5) == 0x085);
  static_assert(TpdoCobId(1, 5) == 0x185 && TpdoCobId(4, 5) == 0x485);
  static_assert(RpdoCobId(1, 5) == 0x205 && RpdoCobId(4, 5) == 0x505);
  static_assert(SdoResponseCobId(5) == 0x585 && SdoRequestCobId(5) == 0x605);
  static_assert(HeartbeatCobId(127) == 0x77F);
  static_assert(!IsValidNodeId(0) && IsValidNodeId(1) && IsValidNodeId(127) && !IsValidNodeId(128));
  EXPECT_EQ(ClassifyCobId(0x000).function, CobFunction::kNmt);
  EXPECT_EQ(ClassifyCobId(0x080).function, CobFunction::kSync);
  const CobIdInfo tpdo3 = ClassifyCobId(0x385);
  EXPECT_EQ(tpdo3.function, CobFunction::kTpdo);
  EXPECT_EQ(tpdo3.pdo, 3);
  EXPECT_EQ(tpdo3.node, 5);
  const CobIdInfo rpdo2 = ClassifyCobId(0x30A);
  EXPECT_EQ(rpdo2.function, CobFunction::kRpdo);
  EXPECT_EQ(rpdo2.pdo, 2);
  EXPECT_EQ(ClassifyCobId(0x77F).function, CobFunction::kHeartbeat);
  EXPECT_EQ(ClassifyCobId(0x590).function, CobFunction::kSdoResponse);
  EXPECT_EQ(ClassifyCobId(0x610).function, CobFunction::kSdoRequest);
  // Not in the set: node 0 of a per-node function, the 0x780 block, beyond 11 bits.
  EXPECT_EQ(ClassifyCobId(0x700).function, CobFunction::kUnknown);
  EXPECT_EQ(ClassifyCobId(0x7E5).function, CobFunction::kUnknown);
  EXPECT_EQ(ClassifyCobId(0x123456).function, CobFunction::kUnknown);
}

TEST(NmtTest, CommandFramesRoundTrip) {
  const struct {
    NmtCommand command;
    std::uint8_t cs;
  } cases[] = {{NmtCommand::kStart, 0x01},
               {NmtCommand::kStop, 0x02},
               {NmtCommand::kEnterPreOperational, 0x80},
               {NmtCommand::kResetNode, 0x81},
               {NmtCommand::kResetCommunication, 0x82}};
  for (const auto& c : cases) {
    const Frame f = MakeNmtCommand(c.command, 9);
    EXPECT_EQ(f.id, 0x000u);
    ASSERT_EQ(f.len, 2);
    EXPECT_EQ(f.data[0], c.cs);
    EXPECT_EQ(f.data[1], 9);
    NmtCommandMessage m;
    ASSERT_TRUE(DecodeNmtCommand(f, &m)) << ToString(c.command);
    EXPECT_EQ(m.command, c.command);
    EXPECT_EQ(m.node, 9);
  }
  EXPECT_STREQ(ToString(NmtCommand::kResetCommunication), "reset communication");
}

TEST(NmtTest, MalformedCommandsAreRejected) {
  NmtCommandMessage m;
  Frame f = MakeNmtCommand(NmtCommand::kStart, 0);
  f.len = 1;
  EXPECT_FALSE(DecodeNmtCommand(f, &m));
  f = MakeNmtCommand(NmtCommand::kStart, 0);
  f.rtr = true;
  EXPECT_FALSE(DecodeNmtCommand(f, &m));
  f = MakeNmtCommand(NmtCommand::kStart, 0);
  f.data[0] = 0x03;  // not a command specifier
  EXPECT_FALSE(DecodeNmtCommand(f, &m));
  f = MakeNmtCommand(NmtCommand::kStart, 0);
  f.data[1] = 200;  // no such node
  EXPECT_FALSE(DecodeNmtCommand(f, &m));
}

TEST(NmtTest, HeartbeatEncodeDecodeMasksToggleBit) {
  const Frame f = MakeHeartbeat(12, NmtState::kOperational);
  EXPECT_EQ(f.id, 0x70Cu);
  ASSERT_EQ(f.len, 1);
  EXPECT_EQ(f.data[0], 0x05);
  HeartbeatMessage m;
  ASSERT_TRUE(DecodeHeartbeat(f, &m));
  EXPECT_EQ(m.node, 12);
  EXPECT_EQ(m.state, NmtState::kOperational);

  Frame toggled = MakeHeartbeat(12, NmtState::kPreOperational);
  toggled.data[0] = 0xFF;  // 0x7F with the node-guarding toggle bit
  ASSERT_TRUE(DecodeHeartbeat(toggled, &m));
  EXPECT_EQ(m.state, NmtState::kPreOperational);
  toggled.data[0] = 0x84;
  ASSERT_TRUE(DecodeHeartbeat(toggled, &m));
  EXPECT_EQ(m.state, NmtState::kStopped);

  const Frame boot = MakeHeartbeat(3, NmtState::kBootUp);
  ASSERT_TRUE(DecodeHeartbeat(boot, &m));
  EXPECT_EQ(m.state, NmtState::kBootUp);
}

TEST(NmtTest, MalformedHeartbeatsAreRejected) {
  HeartbeatMessage m;
  Frame f = MakeHeartbeat(12, NmtState::kOperational);
  f.len = 2;
  EXPECT_FALSE(DecodeHeartbeat(f, &m));
  f = MakeHeartbeat(12, NmtState::kOperational);
  f.rtr = true;  // node guarding request: not a heartbeat
  EXPECT_FALSE(DecodeHeartbeat(f, &m));
  f = MakeHeartbeat(12, NmtState::kOperational);
  f.data[0] = 0x03;  // no such state
  EXPECT_FALSE(DecodeHeartbeat(f, &m));
  f = MakeHeartbeat(12, NmtState::kOperational);
  f.id = 0x185;
  EXPECT_FALSE(DecodeHeartbeat(f, &m));
}

TEST(NmtTest, SyncWithAndWithoutCounter) {
  const Frame plain = MakeSync();
  EXPECT_EQ(plain.id, 0x080u);
  EXPECT_EQ(plain.len, 0);
  EXPECT_TRUE(IsSync(plain));
  const Frame counted = MakeSync(17);
  EXPECT_EQ(counted.len, 1);
  EXPECT_EQ(counted.data[0], 17);
  EXPECT_TRUE(IsSync(counted));
  Frame bad = MakeSync();
  bad.len = 2;
  EXPECT_FALSE(IsSync(bad));
  bad = MakeSync();
  bad.rtr = true;
  EXPECT_FALSE(IsSync(bad));
}

TEST(EmcyTest, EncodeDecodeRoundTrip) {
  EmcyMessage msg;
  msg.error_code = 0x2310;
  msg.error_register = 0x03;
  msg.manufacturer = {1, 2, 3, 4, 5};
  const Frame f = MakeEmcy(7, msg);
  EXPECT_EQ(f.id, 0x087u);
  ASSERT_EQ(f.len, 8);
  EXPECT_EQ(f.data[0], 0x10);  // little-endian code
  EXPECT_EQ(f.data[1], 0x23);
  EXPECT_EQ(f.data[2], 0x03);
  EXPECT_EQ(f.data[7], 5);
  NodeId node = 0;
  EmcyMessage out;
  ASSERT_TRUE(DecodeEmcy(f, &node, &out));
  EXPECT_EQ(node, 7);
  EXPECT_EQ(out.error_code, 0x2310);
  EXPECT_EQ(out.error_register, 0x03);
  EXPECT_EQ(out.manufacturer, msg.manufacturer);
}

TEST(EmcyTest, MalformedEmcyIsRejectedAndOutputsUntouched) {
  EmcyMessage msg;
  msg.error_code = 0x8130;
  Frame f = MakeEmcy(7, msg);
  NodeId node = 99;
  EmcyMessage out;
  out.error_code = 0xABCD;
  for (std::uint8_t len : {0, 2, 7}) {
    f.len = len;
    EXPECT_FALSE(DecodeEmcy(f, &node, &out)) << "len " << int{len};
  }
  f = MakeEmcy(7, msg);
  f.rtr = true;
  EXPECT_FALSE(DecodeEmcy(f, &node, &out));
  f = MakeEmcy(7, msg);
  f.id = 0x080;  // that is SYNC
  EXPECT_FALSE(DecodeEmcy(f, &node, &out));
  f = MakeEmcy(7, msg);
  f.extended = true;
  EXPECT_FALSE(DecodeEmcy(f, &node, &out));
  EXPECT_EQ(node, 99);
  EXPECT_EQ(out.error_code, 0xABCD);
}

TEST(EmcyTest, CodeClasses) {
  EXPECT_STREQ(EmcyCodeClass(0x0000), "error reset / no error");
  EXPECT_STREQ(EmcyCodeClass(0x1000), "generic error");
  EXPECT_STREQ(EmcyCodeClass(0x2310), "current");
  EXPECT_STREQ(EmcyCodeClass(0x3210), "voltage");
  EXPECT_STREQ(EmcyCodeClass(0x4310), "temperature");
  EXPECT_STREQ(EmcyCodeClass(0x5000), "device hardware");
  EXPECT_STREQ(EmcyCodeClass(0x6100), "device software");
  EXPECT_STREQ(EmcyCodeClass(0x7300), "additional modules");
  EXPECT_STREQ(EmcyCodeClass(0x8110), "CAN overrun (objects lost)");
  EXPECT_STREQ(EmcyCodeClass(0x8120), "CAN in error passive mode");
  EXPECT_STREQ(EmcyCodeClass(0x8130), "life guard / heartbeat error");
  EXPECT_STREQ(EmcyCodeClass(0x8140), "recovered from bus-off");
  EXPECT_STREQ(EmcyCodeClass(0x8611), "monitoring");
  EXPECT_STREQ(EmcyCodeClass(0x9000), "external error");
  EXPECT_STREQ(EmcyCodeClass(0xFF42), "device specific");
  EXPECT_STREQ(EmcyCodeClass(0x0100), "unknown error code class");
}

TEST(SdoTextTest, AbortCodesHaveTexts) {
  for (std::uint32_t code :
       {kSdoAbortToggleBit, kSdoAbortTimeout, kSdoAbortCommandSpecifier, kSdoAbortUnsupportedAccess,
        kSdoAbortWriteOnly, kSdoAbortReadOnly, kSdoAbortNoObject, kSdoAbortCannotMap,
        kSdoAbortPdoLength, kSdoAbortLengthMismatch, kSdoAbortNoSubIndex, kSdoAbortValueRange,
        kSdoAbortGeneral, kSdoAbortDeviceState}) {
    EXPECT_STRNE(SdoAbortText(code), "unknown abort code") << std::hex << code;
  }
  EXPECT_STREQ(SdoAbortText(0x06010002), "attempt to write a read only object");
  EXPECT_STREQ(SdoAbortText(0x12345678), "unknown abort code");
  const Frame f = MakeSdoAbort(0x605, 0x1017, 2, kSdoAbortNoSubIndex);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data[0], 0x80);
  EXPECT_EQ(f.data[1], 0x17);
  EXPECT_EQ(f.data[2], 0x10);
  EXPECT_EQ(f.data[3], 2);
  std::uint32_t code = 0;
  std::memcpy(&code, &f.data[4], 4);  // little-endian host
  EXPECT_EQ(code, kSdoAbortNoSubIndex);
}

}  // namespace
}  // namespace hal::canopen
