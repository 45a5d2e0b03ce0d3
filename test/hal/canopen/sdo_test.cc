// SDO client (hal/canopen) against the rig's SDO server over the memory bus: expedited and
// segmented transfers both ways, every abort, timeout, toggle errors on both sides.

#include <gtest/gtest.h>

#include <string>

#include "hal/canopen/little_endian.h"
#include "hal/canopen/nmt.h"
#include "hal/canopen/sdo_client.h"
#include "test/hal/canopen/rig_fixture.h"

namespace wbcd::test {
namespace {

namespace hc = hal::canopen;
using hal::can::Frame;
using rig::Access;
using rig::ObjectType;

class SdoTest : public RigFixture {
 protected:
  void SetUp() override {
    rig::ObjectDictionary& od = slave_.od();
    od.Add(0x2000, 0, ObjectType::kU8, 0);
    od.Add(0x2001, 0, ObjectType::kU16, 0);
    od.Add(0x2002, 0, ObjectType::kU32, 0);
    od.Add(0x2003, 0, ObjectType::kI8, 0);
    od.Add(0x2004, 0, ObjectType::kI16, 0);
    od.Add(0x2005, 0, ObjectType::kI32, 0);
    od.AddString(0x2100, 0, "", Access::kReadWrite);
    od.Add(0x2200, 0, ObjectType::kU16, 0, Access::kWriteOnly);
    od.Add(0x2300, 0, ObjectType::kU16, 10);
    od.SetWriteHook(0x2300, 0, [](std::span<const std::uint8_t> v) -> std::uint32_t {
      return hc::LoadLittleEndian(v.data(), 2) > 1000 ? hc::kSdoAbortValueRange : 0;
    });
    slave_.PowerOn(0);
    Drain();  // the boot-up
  }

  /// Runs `f` and returns the SdoError it throws (fails the test if it does not).
  template <typename F>
  hc::SdoError ExpectSdoError(F f) {
    try {
      f();
    } catch (const hc::SdoError& e) {
      return e;
    }
    ADD_FAILURE() << "no SdoError";
    return hc::SdoError("none", 0, 0, 0, 0, false);
  }

  void ExpectAbort(std::uint32_t code, const hc::SdoError& e) {
    EXPECT_EQ(e.abort_code(), code) << e.what();
    EXPECT_FALSE(e.timed_out());
    EXPECT_NE(std::string(e.what()).find(hc::SdoAbortText(code)), std::string::npos) << e.what();
  }
};

TEST_F(SdoTest, ExpeditedTypedWritesAndReadsRoundTrip) {
  hc::SdoWriteValue<std::uint8_t>(*master_, kSlaveNode, 0x2000, 0, 0xAB, options_);
  hc::SdoWriteValue<std::uint16_t>(*master_, kSlaveNode, 0x2001, 0, 0xBEEF, options_);
  hc::SdoWriteValue<std::uint32_t>(*master_, kSlaveNode, 0x2002, 0, 0xDEADBEEF, options_);
  hc::SdoWriteValue<std::int8_t>(*master_, kSlaveNode, 0x2003, 0, -5, options_);
  hc::SdoWriteValue<std::int16_t>(*master_, kSlaveNode, 0x2004, 0, -1234, options_);
  hc::SdoWriteValue<std::int32_t>(*master_, kSlaveNode, 0x2005, 0, -123456789, options_);
  EXPECT_EQ(slave_.od().Get(0x2002, 0), 0xDEADBEEF);
  EXPECT_EQ(slave_.od().Get(0x2005, 0), -123456789);
  EXPECT_EQ(hc::SdoReadValue<std::uint8_t>(*master_, kSlaveNode, 0x2000, 0, options_), 0xAB);
  EXPECT_EQ(hc::SdoReadValue<std::uint16_t>(*master_, kSlaveNode, 0x2001, 0, options_), 0xBEEF);
  EXPECT_EQ(hc::SdoReadValue<std::uint32_t>(*master_, kSlaveNode, 0x2002, 0, options_),
            0xDEADBEEFu);
  EXPECT_EQ(hc::SdoReadValue<std::int8_t>(*master_, kSlaveNode, 0x2003, 0, options_), -5);
  EXPECT_EQ(hc::SdoReadValue<std::int16_t>(*master_, kSlaveNode, 0x2004, 0, options_), -1234);
  EXPECT_EQ(hc::SdoReadValue<std::int32_t>(*master_, kSlaveNode, 0x2005, 0, options_), -123456789);
  // The identity object the slave itself provides.
  EXPECT_EQ(hc::SdoReadValue<std::uint32_t>(*master_, kSlaveNode, 0x1018, 4, options_), kSlaveNode);
}

TEST_F(SdoTest, ExpeditedFramesOnTheWire) {
  network_.ClearSent();
  hc::SdoWriteValue<std::uint16_t>(*master_, kSlaveNode, 0x2001, 0, 0x1234, options_);
  ASSERT_EQ(network_.sent().size(), 2u);
  const Frame& req = network_.sent()[0];
  EXPECT_EQ(req.id, 0x605u);
  EXPECT_EQ(req.data[0], 0x2B);  // ccs=1, n=2, e=1, s=1
  EXPECT_EQ(req.data[1], 0x01);
  EXPECT_EQ(req.data[2], 0x20);
  EXPECT_EQ(req.data[4], 0x34);
  const Frame& resp = network_.sent()[1];
  EXPECT_EQ(resp.id, 0x585u);
  EXPECT_EQ(resp.data[0], 0x60);
}

TEST_F(SdoTest, SegmentedStringsRoundTrip) {
  // 5 bytes (one partial segment), exactly 7 (one full segment), 14 (two full), 40 (six).
  for (const std::string& s : {std::string("hello"), std::string("seven!!"),
                               std::string("fourteen bytes"), std::string(40, 'x') + ""}) {
    hc::SdoWriteString(*master_, kSlaveNode, 0x2100, 0, s, options_);
    EXPECT_EQ(slave_.od().GetString(0x2100, 0), s);
    EXPECT_EQ(hc::SdoReadString(*master_, kSlaveNode, 0x2100, 0, options_), s);
  }
  EXPECT_EQ(hc::SdoReadString(*master_, kSlaveNode, 0x1008, 0, options_), "wbcd rig node");
}

TEST_F(SdoTest, SevenByteStringIsOneSegmentWithTheLastBit) {
  network_.ClearSent();
  hc::SdoWriteString(*master_, kSlaveNode, 0x2100, 0, "ABCDEFG", options_);
  // initiate (size 7), its response, one segment (n=0, c=1), its response.
  ASSERT_EQ(network_.sent().size(), 4u);
  EXPECT_EQ(network_.sent()[0].data[0], 0x21);
  EXPECT_EQ(network_.sent()[0].data[4], 7);
  EXPECT_EQ(network_.sent()[2].data[0], 0x01);
  EXPECT_EQ(network_.sent()[2].data[7], 'G');
  EXPECT_EQ(network_.sent()[3].data[0], 0x20);
}

TEST_F(SdoTest, EightByteStringNeedsTwoSegmentsWithToggle) {
  network_.ClearSent();
  hc::SdoWriteString(*master_, kSlaveNode, 0x2100, 0, "ABCDEFGH", options_);
  ASSERT_EQ(network_.sent().size(), 6u);
  EXPECT_EQ(network_.sent()[2].data[0], 0x00);  // t=0, 7 bytes, more follow
  EXPECT_EQ(network_.sent()[3].data[0], 0x20);  // ack t=0
  EXPECT_EQ(network_.sent()[4].data[0], 0x1D);  // t=1, n=6 (1 byte), c=1
  EXPECT_EQ(network_.sent()[5].data[0], 0x30);  // ack t=1
}

TEST_F(SdoTest, ObjectDoesNotExist) {
  const hc::SdoError e = ExpectSdoError(
      [&] { hc::SdoWriteValue<std::uint8_t>(*master_, kSlaveNode, 0x3000, 0, 1, options_); });
  ExpectAbort(hc::kSdoAbortNoObject, e);
  EXPECT_EQ(e.node(), kSlaveNode);
  EXPECT_EQ(e.index(), 0x3000);
  const std::string what = e.what();
  EXPECT_NE(what.find("node 5"), std::string::npos) << what;
  EXPECT_NE(what.find("0x3000:00"), std::string::npos) << what;
  EXPECT_NE(what.find("0x06020000"), std::string::npos) << what;
  ExpectAbort(hc::kSdoAbortNoObject, ExpectSdoError([&] {
                hc::SdoReadValue<std::uint8_t>(*master_, kSlaveNode, 0x3000, 0, options_);
              }));
}

TEST_F(SdoTest, SubIndexDoesNotExist) {
  const hc::SdoError e = ExpectSdoError(
      [&] { hc::SdoReadValue<std::uint32_t>(*master_, kSlaveNode, 0x1018, 9, options_); });
  ExpectAbort(hc::kSdoAbortNoSubIndex, e);
  EXPECT_NE(std::string(e.what()).find("0x1018:09"), std::string::npos) << e.what();
}

TEST_F(SdoTest, ReadOnlyAndWriteOnly) {
  ExpectAbort(hc::kSdoAbortReadOnly, ExpectSdoError([&] {
                hc::SdoWriteValue<std::uint32_t>(*master_, kSlaveNode, 0x1000, 0, 1, options_);
              }));
  // A segmented write to a read-only string is refused at the initiate.
  ExpectAbort(hc::kSdoAbortReadOnly, ExpectSdoError([&] {
                hc::SdoWriteString(*master_, kSlaveNode, 0x1008, 0, "new name!", options_);
              }));
  EXPECT_EQ(slave_.od().GetString(0x1008, 0), "wbcd rig node");
  ExpectAbort(hc::kSdoAbortWriteOnly, ExpectSdoError([&] {
                hc::SdoReadValue<std::uint16_t>(*master_, kSlaveNode, 0x2200, 0, options_);
              }));
  hc::SdoWriteValue<std::uint16_t>(*master_, kSlaveNode, 0x2200, 0, 7,
                                   options_);  // writing it works
  EXPECT_EQ(slave_.od().Get(0x2200, 0), 7);
}

TEST_F(SdoTest, LengthMismatch) {
  // Expedited: 4 bytes into a 2-byte object.
  ExpectAbort(hc::kSdoAbortLengthMismatch, ExpectSdoError([&] {
                hc::SdoWriteValue<std::uint32_t>(*master_, kSlaveNode, 0x2001, 0, 1, options_);
              }));
  // Segmented: 9 bytes into a 4-byte object.
  ExpectAbort(hc::kSdoAbortLengthMismatch, ExpectSdoError([&] {
                hc::SdoWriteString(*master_, kSlaveNode, 0x2002, 0, "123456789", options_);
              }));
  // A typed read of the wrong width fails on the client side, naming both sizes.
  const hc::SdoError e = ExpectSdoError(
      [&] { hc::SdoReadValue<std::uint32_t>(*master_, kSlaveNode, 0x2001, 0, options_); });
  EXPECT_EQ(e.abort_code(), 0u);
  EXPECT_NE(std::string(e.what()).find("expected 4 bytes, the node sent 2"), std::string::npos)
      << e.what();
}

TEST_F(SdoTest, WriteHookRejectsValue) {
  ExpectAbort(hc::kSdoAbortValueRange, ExpectSdoError([&] {
                hc::SdoWriteValue<std::uint16_t>(*master_, kSlaveNode, 0x2300, 0, 5000, options_);
              }));
  EXPECT_EQ(slave_.od().Get(0x2300, 0), 10);
  hc::SdoWriteValue<std::uint16_t>(*master_, kSlaveNode, 0x2300, 0, 500, options_);
  EXPECT_EQ(slave_.od().Get(0x2300, 0), 500);
}

TEST_F(SdoTest, ClientTimeoutSendsAbortAndNamesTheWait) {
  slave_.PowerOff();
  network_.ClearSent();
  const hc::SdoError e = ExpectSdoError(
      [&] { hc::SdoReadValue<std::uint16_t>(*master_, kSlaveNode, 0x2001, 0, options_); });
  EXPECT_TRUE(e.timed_out());
  EXPECT_EQ(e.abort_code(), hc::kSdoAbortTimeout);
  EXPECT_NE(std::string(e.what()).find("no response within 50 ms"), std::string::npos) << e.what();
  ASSERT_EQ(network_.sent().size(), 2u);  // the request, then the client's abort
  const Frame& abort = network_.sent()[1];
  EXPECT_EQ(abort.id, 0x605u);
  EXPECT_EQ(abort.data[0], 0x80);
  EXPECT_EQ(hc::LoadLittleEndian(&abort.data[4], 4), hc::kSdoAbortTimeout);
}

TEST_F(SdoTest, OtherFramesReachTheCallback) {
  // An EMCY and a heartbeat queued for the master while it waits for the SDO response.
  slave_.SendEmcy(0x4310, 0x09);
  ASSERT_EQ(rig_bus_->Send(hc::MakeHeartbeat(kSlaveNode, hc::NmtState::kPreOperational)),
            hal::can::SendStatus::kOk);
  EXPECT_EQ(hc::SdoReadValue<std::uint8_t>(*master_, kSlaveNode, 0x2000, 0, options_), 0);
  ASSERT_EQ(others_.size(), 2u);
  EXPECT_EQ(others_[0].id, 0x085u);
  EXPECT_EQ(others_[1].id, 0x705u);
}

TEST_F(SdoTest, ServerAbortsWrongToggleFromClient) {
  Frame init;
  init.id = 0x605;
  init.len = 8;
  init.data = {0x21, 0x00, 0x21, 0x00, 14, 0, 0, 0};  // segmented download of 14 bytes
  MasterSend(init);
  auto frames = Drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].data[0], 0x60);
  Frame seg;
  seg.id = 0x605;
  seg.len = 8;
  seg.data = {0x10, 'a', 'b', 'c', 'd', 'e', 'f', 'g'};  // t=1, but the first must be t=0
  MasterSend(seg);
  frames = Drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].data[0], 0x80);
  EXPECT_EQ(hc::LoadLittleEndian(&frames[0].data[4], 4), hc::kSdoAbortToggleBit);
  EXPECT_EQ(slave_.sdo_server().last_abort_code(), hc::kSdoAbortToggleBit);
  EXPECT_EQ(slave_.od().GetString(0x2100, 0), "");
}

TEST_F(SdoTest, ServerAbortsSegmentWithoutTransferAndUnknownSpecifier) {
  Frame seg;
  seg.id = 0x605;
  seg.len = 8;
  seg.data = {0x60, 0, 0, 0, 0, 0, 0, 0};  // upload segment, no upload in progress
  MasterSend(seg);
  auto frames = Drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(hc::LoadLittleEndian(&frames[0].data[4], 4), hc::kSdoAbortCommandSpecifier);
  seg.data[0] = 0xC0;  // block download: not supported
  MasterSend(seg);
  frames = Drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(hc::LoadLittleEndian(&frames[0].data[4], 4), hc::kSdoAbortCommandSpecifier);
}

TEST_F(SdoTest, ServerIgnoresMalformedRequestsAndClientAborts) {
  Frame f;
  f.id = 0x605;
  f.len = 4;  // SDO frames are 8 bytes
  f.data[0] = 0x40;
  MasterSend(f);
  f.len = 0;
  f.rtr = true;
  MasterSend(f);
  EXPECT_TRUE(Drain().empty());
  EXPECT_EQ(slave_.counters().malformed, 2);
  // A client abort gets no answer and ends the server's transfer.
  MasterSend(hc::MakeSdoAbort(0x605, 0x2100, 0, hc::kSdoAbortGeneral));
  EXPECT_TRUE(Drain().empty());
  EXPECT_EQ(slave_.sdo_server().counters().aborts_received, 1);
}

// The state machine alone, with this test as the server.
class SdoClientTest : public ::testing::Test {
 protected:
  hal::can::MemoryBusNetwork network_;
  hal::can::MemoryEndpoint* client_bus_ = network_.AddEndpoint();
  hal::can::MemoryEndpoint* server_bus_ = network_.AddEndpoint();
  hc::SdoClient client_{client_bus_, 9};

  Frame Request() {
    Frame f;
    EXPECT_EQ(server_bus_->Receive(&f), hal::can::ReceiveStatus::kFrame);
    EXPECT_EQ(f.id, 0x609u);
    return f;
  }
  static Frame Response(std::array<std::uint8_t, 8> data) {
    Frame f;
    f.id = 0x589;
    f.len = 8;
    std::copy(data.begin(), data.end(), f.data.begin());
    return f;
  }
};

TEST_F(SdoClientTest, WrongToggleFromServerAbortsTheUpload) {
  ASSERT_TRUE(client_.StartUpload(0x1008, 0, 0, 1000));
  EXPECT_FALSE(client_.StartUpload(0x1008, 0, 0, 1000));  // busy
  EXPECT_EQ(Request().data[0], 0x40);
  EXPECT_TRUE(client_.OnFrame(Response({0x41, 0x08, 0x10, 0x00, 14, 0, 0, 0}), 10));
  EXPECT_EQ(Request().data[0], 0x60);  // first segment request, t=0
  EXPECT_TRUE(client_.OnFrame(Response({0x10, 'a', 'b', 'c', 'd', 'e', 'f', 'g'}), 20));  // t=1
  EXPECT_EQ(client_.Poll(20), hc::SdoResult::kAborted);
  EXPECT_EQ(client_.abort_code(), hc::kSdoAbortToggleBit);
  EXPECT_FALSE(client_.aborted_by_server());
  const Frame abort = Request();
  EXPECT_EQ(abort.data[0], 0x80);
  EXPECT_EQ(hc::LoadLittleEndian(&abort.data[4], 4), hc::kSdoAbortToggleBit);
}

TEST_F(SdoClientTest, WrongToggleInDownloadAckAborts) {
  const std::uint8_t data[10] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  ASSERT_TRUE(client_.StartDownload(0x2100, 0, data, 0, 1000));
  EXPECT_EQ(Request().data[0], 0x21);
  client_.OnFrame(Response({0x60, 0x00, 0x21, 0x00, 0, 0, 0, 0}), 1);
  EXPECT_EQ(Request().data[0], 0x00);
  client_.OnFrame(Response({0x30, 0, 0, 0, 0, 0, 0, 0}), 2);  // ack with t=1 for t=0
  EXPECT_EQ(client_.Poll(2), hc::SdoResult::kAborted);
  EXPECT_EQ(client_.abort_code(), hc::kSdoAbortToggleBit);
}

TEST_F(SdoClientTest, ServerAbortAndForeignAndMalformedFrames) {
  ASSERT_TRUE(client_.StartUpload(0x2000, 1, 0, 1000));
  Request();
  Frame other = Response({0x43, 0, 0x20, 1, 0, 0, 0, 0});
  other.id = 0x588;  // another node's response
  EXPECT_FALSE(client_.OnFrame(other, 1));
  Frame short_frame = Response({0x43, 0, 0x20, 1, 0, 0, 0, 0});
  short_frame.len = 3;
  EXPECT_TRUE(client_.OnFrame(short_frame, 1));
  EXPECT_EQ(client_.malformed(), 1);
  EXPECT_EQ(client_.Poll(1), hc::SdoResult::kInProgress);
  EXPECT_TRUE(client_.OnFrame(hc::MakeSdoAbort(0x589, 0x2000, 1, hc::kSdoAbortDeviceState), 2));
  EXPECT_EQ(client_.Poll(2), hc::SdoResult::kAborted);
  EXPECT_TRUE(client_.aborted_by_server());
  EXPECT_EQ(client_.abort_code(), hc::kSdoAbortDeviceState);
  // Once finished, a late response is not the transfer's any more.
  EXPECT_FALSE(client_.OnFrame(Response({0x43, 0, 0x20, 1, 0, 0, 0, 0}), 3));
}

TEST_F(SdoClientTest, WrongCommandSpecifierOrMultiplexerAborts) {
  ASSERT_TRUE(client_.StartUpload(0x2000, 1, 0, 1000));
  Request();
  client_.OnFrame(Response({0x60, 0x00, 0x20, 0x01, 0, 0, 0, 0}), 1);  // a download response
  EXPECT_EQ(client_.Poll(1), hc::SdoResult::kAborted);
  EXPECT_EQ(client_.abort_code(), hc::kSdoAbortCommandSpecifier);
  Request();  // the abort
  ASSERT_TRUE(client_.StartUpload(0x2000, 1, 10, 1000));
  Request();
  client_.OnFrame(Response({0x4F, 0x01, 0x20, 0x01, 7, 0, 0, 0}), 11);  // 0x2001:01, not ours
  EXPECT_EQ(client_.Poll(11), hc::SdoResult::kAborted);
  EXPECT_EQ(client_.abort_code(), hc::kSdoAbortGeneral);
}

TEST_F(SdoClientTest, TimeoutIsPerResponse) {
  ASSERT_TRUE(client_.StartUpload(0x1008, 0, 0, 1000));
  Request();
  EXPECT_EQ(client_.Poll(1000), hc::SdoResult::kInProgress);
  client_.OnFrame(Response({0x41, 0x08, 0x10, 0x00, 14, 0, 0, 0}), 900);
  EXPECT_EQ(client_.Poll(1800), hc::SdoResult::kInProgress);  // 900 us after the last request
  EXPECT_EQ(client_.Poll(1901), hc::SdoResult::kTimedOut);
  EXPECT_EQ(client_.abort_code(), hc::kSdoAbortTimeout);
}

}  // namespace
}  // namespace wbcd::test
