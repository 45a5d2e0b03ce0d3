// The rig's NMT slave driven by the master's NMT commands, and malformed frames sent to it.

#include <gtest/gtest.h>

#include <vector>

#include "hal/canopen/emcy.h"
#include "hal/canopen/nmt.h"
#include "test/hal/canopen/rig_fixture.h"

namespace wbcd::test {
namespace {

namespace hc = hal::canopen;
using hal::can::Frame;
using hc::NmtCommand;
using hc::NmtState;

class NmtSlaveTest : public RigFixture {
 protected:
  void SetUp() override {
    slave_.od().Add(0x2000, 0, rig::ObjectType::kU32, 1);
    slave_.set_on_state([this](NmtState s) { states_.push_back(s); });
    slave_.set_on_reset([this](bool node) { resets_.push_back(node); });
  }
  void Command(NmtCommand c, hc::NodeId node = kSlaveNode) {
    MasterSend(hc::MakeNmtCommand(c, node));
  }
  /// The heartbeat state the slave reports next.
  NmtState ReportedState() {
    Drain();
    now_ += 200'000;
    slave_.Tick(now_);
    const auto frames = Drain();
    hc::HeartbeatMessage hb;
    if (frames.size() != 1 || !hc::DecodeHeartbeat(frames[0], &hb)) return NmtState::kUnknown;
    return hb.state;
  }

  std::vector<NmtState> states_;
  std::vector<bool> resets_;
  std::int64_t now_ = 0;
};

TEST_F(NmtSlaveTest, PowerOnSendsBootUpAndEntersPreOperational) {
  EXPECT_FALSE(slave_.Process(hc::MakeNmtCommand(NmtCommand::kStart, 0), 0));  // unpowered
  slave_.PowerOn(0);
  const auto frames = Drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, 0x705u);
  ASSERT_EQ(frames[0].len, 1);
  EXPECT_EQ(frames[0].data[0], 0x00);
  EXPECT_EQ(slave_.state(), NmtState::kPreOperational);
  EXPECT_EQ(ReportedState(), NmtState::kPreOperational);
}

TEST_F(NmtSlaveTest, CommandsMoveTheStateMachine) {
  slave_.PowerOn(0);
  Command(NmtCommand::kStart);
  EXPECT_EQ(slave_.state(), NmtState::kOperational);
  EXPECT_EQ(ReportedState(), NmtState::kOperational);
  Command(NmtCommand::kStop);
  EXPECT_EQ(slave_.state(), NmtState::kStopped);
  EXPECT_EQ(ReportedState(), NmtState::kStopped);
  Command(NmtCommand::kEnterPreOperational);
  EXPECT_EQ(slave_.state(), NmtState::kPreOperational);
  Command(NmtCommand::kStart, 0);  // broadcast
  EXPECT_EQ(slave_.state(), NmtState::kOperational);
  Command(NmtCommand::kStop, 6);  // another node
  EXPECT_EQ(slave_.state(), NmtState::kOperational);
  EXPECT_EQ(slave_.counters().nmt_commands, 4);
  const std::vector<NmtState> expected = {NmtState::kPreOperational, NmtState::kOperational,
                                          NmtState::kStopped, NmtState::kPreOperational,
                                          NmtState::kOperational};
  EXPECT_EQ(states_, expected);
}

TEST_F(NmtSlaveTest, StoppedNodeAnswersNoSdo) {
  slave_.PowerOn(0);
  Command(NmtCommand::kStop);
  Drain();
  options_.timeout_ms = 10;
  EXPECT_THROW(hc::SdoReadValue<std::uint32_t>(*master_, kSlaveNode, 0x2000, 0, options_),
               hc::SdoError);
  Command(NmtCommand::kEnterPreOperational);
  EXPECT_EQ(hc::SdoReadValue<std::uint32_t>(*master_, kSlaveNode, 0x2000, 0, options_), 1u);
}

TEST_F(NmtSlaveTest, ResetCommunicationRestoresOnlyTheCommunicationArea) {
  slave_.PowerOn(0);
  hc::SdoWriteValue<std::uint16_t>(*master_, kSlaveNode, 0x1017, 0, 20, options_);
  hc::SdoWriteValue<std::uint32_t>(*master_, kSlaveNode, 0x2000, 0, 99, options_);
  Command(NmtCommand::kStart);
  Drain();
  Command(NmtCommand::kResetCommunication);
  const auto frames = Drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, 0x705u);
  EXPECT_EQ(frames[0].data[0], 0x00);  // boot-up again
  EXPECT_EQ(slave_.state(), NmtState::kPreOperational);
  EXPECT_EQ(slave_.od().Get(0x1017, 0), 100);  // power-on value
  EXPECT_EQ(slave_.od().Get(0x2000, 0), 99);   // device area kept
  ASSERT_EQ(resets_.size(), 1u);
  EXPECT_FALSE(resets_[0]);
}

TEST_F(NmtSlaveTest, ResetNodeRestoresEverything) {
  slave_.PowerOn(0);
  hc::SdoWriteValue<std::uint32_t>(*master_, kSlaveNode, 0x2000, 0, 99, options_);
  hc::SdoWriteValue<std::uint16_t>(*master_, kSlaveNode, 0x1017, 0, 20, options_);
  Command(NmtCommand::kResetNode);
  EXPECT_EQ(slave_.od().Get(0x2000, 0), 1);
  EXPECT_EQ(slave_.od().Get(0x1017, 0), 100);
  ASSERT_EQ(resets_.size(), 1u);
  EXPECT_TRUE(resets_[0]);
  EXPECT_EQ(slave_.state(), NmtState::kPreOperational);
}

TEST_F(NmtSlaveTest, MalformedAndForeignFramesAreCountedAndIgnored) {
  slave_.PowerOn(0);
  Command(NmtCommand::kStart);
  Drain();
  const NmtState before = slave_.state();
  Frame nmt_short = hc::MakeNmtCommand(NmtCommand::kStop, kSlaveNode);
  nmt_short.len = 1;
  Frame nmt_bad_cs = hc::MakeNmtCommand(NmtCommand::kStop, kSlaveNode);
  nmt_bad_cs.data[0] = 0x42;
  Frame sync_long = hc::MakeSync();
  sync_long.len = 4;
  Frame sdo_rtr;
  sdo_rtr.id = 0x605;
  sdo_rtr.rtr = true;
  Frame sdo_short;
  sdo_short.id = 0x605;
  sdo_short.len = 2;
  for (const Frame& f : {nmt_short, nmt_bad_cs, sync_long, sdo_rtr, sdo_short}) MasterSend(f);
  EXPECT_EQ(slave_.counters().malformed, 5);
  Frame unknown;
  unknown.id = 0x7E5;  // not in the pre-defined set
  unknown.len = 8;
  Frame extended;
  extended.id = 0x605;
  extended.extended = true;
  extended.len = 8;
  Frame other_node_sdo;
  other_node_sdo.id = 0x606;
  other_node_sdo.len = 8;
  for (const Frame& f : {unknown, extended, other_node_sdo}) MasterSend(f);
  EXPECT_EQ(slave_.counters().ignored, 3);
  EXPECT_EQ(slaves_.unclaimed(), 6);  // all eight but the two on its SDO channel
  EXPECT_TRUE(Drain().empty());       // no answer to any of them
  EXPECT_EQ(slave_.state(), before);
}

TEST_F(NmtSlaveTest, EmcyProducerUsesObject1014AndIsSilentWhenStopped) {
  slave_.PowerOn(0);
  Drain();
  slave_.SendEmcy(0x2310, 0x03, {9, 8, 7, 6, 5});
  auto frames = Drain();
  ASSERT_EQ(frames.size(), 1u);
  hc::NodeId node = 0;
  hc::EmcyMessage m;
  ASSERT_TRUE(hc::DecodeEmcy(frames[0], &node, &m));
  EXPECT_EQ(node, kSlaveNode);
  EXPECT_EQ(m.error_code, 0x2310);
  EXPECT_EQ(m.manufacturer[0], 9);
  EXPECT_EQ(slave_.od().Get(0x1001, 0), 0x03);  // the error register follows
  Command(NmtCommand::kStop);
  Drain();
  slave_.SendEmcy(0x2310, 0x03);
  EXPECT_TRUE(Drain().empty());
  Command(NmtCommand::kEnterPreOperational);
  hc::SdoWriteValue<std::uint32_t>(*master_, kSlaveNode, 0x1014, 0, 0x80000085,
                                   options_);  // bit 31: disabled
  slave_.SendEmcy(0x2310, 0x03);
  EXPECT_TRUE(Drain().empty());
  EXPECT_EQ(slave_.counters().emcys, 1);
}

}  // namespace
}  // namespace wbcd::test
