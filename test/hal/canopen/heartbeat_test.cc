// Heartbeat producer and consumer on the master, boot-up (reset) detection, and the rig
// slave's consumer of the master heartbeat (0x1016).

#include <gtest/gtest.h>

#include "hal/canopen/emcy.h"
#include "hal/canopen/heartbeat.h"
#include "test/hal/canopen/rig_fixture.h"

namespace wbcd::test {
namespace {

namespace hc = hal::canopen;
using hal::can::Frame;
using hc::HeartbeatConsumer;
using hc::HeartbeatProducer;
using hc::NmtState;

Frame Heartbeat(hc::NodeId node, NmtState state, std::int64_t stamp_us) {
  Frame f = hc::MakeHeartbeat(node, state);
  f.stamp_us = stamp_us;
  return f;
}

TEST(HeartbeatProducerTest, SendsAtOnceThenEveryPeriod) {
  HeartbeatProducer p(0x7F, 10'000);
  p.set_state(NmtState::kOperational);
  auto f = p.Due(1'000);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->id, 0x77Fu);
  EXPECT_EQ(f->data[0], 0x05);
  EXPECT_FALSE(p.Due(10'999).has_value());
  EXPECT_TRUE(p.Due(11'000).has_value());
  EXPECT_FALSE(p.Due(20'000).has_value());
  EXPECT_TRUE(p.Due(21'500).has_value());  // a little late: the schedule holds
  EXPECT_TRUE(p.Due(31'000).has_value());
  EXPECT_TRUE(p.Due(90'000).has_value());  // stalled: restarts, no burst
  EXPECT_FALSE(p.Due(95'000).has_value());
  HeartbeatProducer off(0x7F, 0);
  EXPECT_FALSE(off.Due(0).has_value());
  EXPECT_THROW(HeartbeatProducer(0, 1000), std::invalid_argument);
}

TEST(HeartbeatConsumerTest, AddRejectsBadEntries) {
  HeartbeatConsumer c;
  c.Add(3, 1000);
  EXPECT_THROW(c.Add(3, 1000), std::invalid_argument);
  EXPECT_THROW(c.Add(0, 1000), std::invalid_argument);
  EXPECT_THROW(c.Add(4, 0), std::invalid_argument);
  for (int n = 10; n < 10 + static_cast<int>(HeartbeatConsumer::kCapacity) - 1; ++n) {
    c.Add(static_cast<hc::NodeId>(n), 1000);
  }
  EXPECT_THROW(c.Add(120, 1000), std::length_error);
}

TEST(HeartbeatConsumerTest, NeverHeardTimesOutAfterStartPlusTimeout) {
  HeartbeatConsumer c;
  c.Add(3, 50'000);
  c.Add(4, 50'000);
  c.Start(1'000'000);
  EXPECT_EQ(c.Check(1'050'000), 0);
  EXPECT_TRUE(c.Observe(Heartbeat(4, NmtState::kPreOperational, 1'040'000)));
  EXPECT_EQ(c.Check(1'050'001), 1);
  EXPECT_TRUE(c.Find(3)->timed_out);
  EXPECT_FALSE(c.Find(3)->heard);
  EXPECT_FALSE(c.Find(4)->timed_out);
  EXPECT_EQ(c.Check(1'060'000), 0);  // counted once
  EXPECT_EQ(c.Find(3)->timeout_count, 1);
  EXPECT_TRUE(c.any_timed_out());
}

TEST(HeartbeatConsumerTest, SilenceTimesOutAndHearingAgainRecovers) {
  HeartbeatConsumer c;
  c.Add(3, 50'000);
  c.Start(0);
  EXPECT_TRUE(c.Observe(Heartbeat(3, NmtState::kOperational, 10'000)));
  EXPECT_EQ(c.Find(3)->state, NmtState::kOperational);
  EXPECT_EQ(c.Find(3)->last_heard_us, 10'000);
  EXPECT_EQ(c.Check(60'000), 0);
  EXPECT_EQ(c.Check(60'001), 1);
  EXPECT_TRUE(c.Observe(Heartbeat(3, NmtState::kOperational, 70'000)));
  EXPECT_FALSE(c.Find(3)->timed_out);
  EXPECT_FALSE(c.any_timed_out());
  EXPECT_EQ(c.Check(130'000), 1);
  EXPECT_EQ(c.Find(3)->timeout_count, 2);
}

TEST(HeartbeatConsumerTest, BootUpAfterOperationalIsANodeReset) {
  HeartbeatConsumer c;
  c.Add(3, 50'000);
  c.Start(0);
  c.Observe(Heartbeat(3, NmtState::kBootUp, 1));  // first boot-up: not a reset
  c.Observe(Heartbeat(3, NmtState::kPreOperational, 2));
  EXPECT_EQ(c.Find(3)->reset_count, 0);
  c.Observe(Heartbeat(3, NmtState::kOperational, 3));
  c.Observe(Heartbeat(3, NmtState::kBootUp, 4));
  EXPECT_EQ(c.Find(3)->reset_count, 1);
  EXPECT_TRUE(c.Find(3)->reset_pending);
  c.ClearReset(3);
  EXPECT_FALSE(c.Find(3)->reset_pending);
  c.Observe(Heartbeat(3, NmtState::kBootUp, 5));  // not operational in between
  EXPECT_EQ(c.Find(3)->reset_count, 1);
}

TEST(HeartbeatConsumerTest, ForeignAndMalformedFrames) {
  HeartbeatConsumer c;
  c.Add(3, 50'000);
  c.Start(0);
  EXPECT_FALSE(c.Observe(Heartbeat(9, NmtState::kOperational, 1)));  // not monitored
  Frame bad = Heartbeat(3, NmtState::kOperational, 1);
  bad.len = 3;
  EXPECT_FALSE(c.Observe(bad));
  bad = Heartbeat(3, NmtState::kOperational, 1);
  bad.rtr = true;
  EXPECT_FALSE(c.Observe(bad));
  bad = Heartbeat(3, NmtState::kOperational, 1);
  bad.data[0] = 0x01;
  EXPECT_FALSE(c.Observe(bad));
  Frame pdo;
  pdo.id = 0x183;
  pdo.len = 8;
  EXPECT_FALSE(c.Observe(pdo));
  EXPECT_EQ(c.malformed(), 3);
  EXPECT_FALSE(c.Find(3)->heard);
}

class HeartbeatRigTest : public RigFixture {
 protected:
  /// Advances the rig clock to `t_us`: slave ticks, master observes.
  void RunUntil(std::int64_t t_us, bool master_sends) {
    for (; now_ <= t_us; now_ += 1'000) {
      network_.set_now_us(now_);
      if (master_sends) {
        if (auto f = producer_.Due(now_)) master_->Send(*f);
      }
      Pump();
      slave_.Tick(now_);
      for (const Frame& f : Drain()) {
        if (!consumer_.Observe(f)) others_.push_back(f);
      }
      consumer_.Check(now_);
    }
  }
  std::int64_t now_ = 0;
  HeartbeatProducer producer_{kMasterNode, 20'000};
  HeartbeatConsumer consumer_;
};

TEST_F(HeartbeatRigTest, MasterDetectsSilentSlaveAndItsReset) {
  consumer_.Add(kSlaveNode, 150'000);  // 1.5 x the slave's 100 ms
  consumer_.Start(0);
  slave_.PowerOn(0);
  RunUntil(500'000, true);
  const hc::NodeHeartbeat* n = consumer_.Find(kSlaveNode);
  EXPECT_TRUE(n->heard);
  EXPECT_FALSE(n->timed_out);
  EXPECT_EQ(n->state, NmtState::kPreOperational);

  MasterSend(hc::MakeNmtCommand(hc::NmtCommand::kStart, kSlaveNode));
  RunUntil(700'000, true);
  EXPECT_EQ(n->state, NmtState::kOperational);
  MasterSend(hc::MakeNmtCommand(hc::NmtCommand::kResetNode, kSlaveNode));
  RunUntil(710'000, true);
  EXPECT_EQ(n->reset_count, 1);
  EXPECT_TRUE(n->reset_pending);

  slave_.PowerOff();
  RunUntil(1'000'000, true);
  EXPECT_TRUE(n->timed_out);
  EXPECT_EQ(n->timeout_count, 1);
}

TEST_F(HeartbeatRigTest, SlaveDetectsLostMasterHeartbeat) {
  int lost_calls = 0;
  slave_.set_on_master_heartbeat_lost([&] { ++lost_calls; });
  slave_.PowerOn(0);
  // 0x1016 sub 1: master node 0x7F, 50 ms.
  hc::SdoWriteValue<std::uint32_t>(*master_, kSlaveNode, 0x1016, 1,
                                   (std::uint32_t{kMasterNode} << 16) | 50, options_);
  // Not monitored before the master's first heartbeat.
  RunUntil(200'000, false);
  EXPECT_FALSE(slave_.master_heartbeat_lost());
  MasterSend(hc::MakeNmtCommand(hc::NmtCommand::kStart, kSlaveNode));
  RunUntil(400'000, true);
  EXPECT_FALSE(slave_.master_heartbeat_lost());
  EXPECT_EQ(slave_.state(), NmtState::kOperational);
  others_.clear();
  RunUntil(600'000, false);  // the daemon died
  EXPECT_TRUE(slave_.master_heartbeat_lost());
  EXPECT_EQ(lost_calls, 1);
  EXPECT_EQ(slave_.counters().master_heartbeat_losses, 1);
  EXPECT_EQ(slave_.state(), NmtState::kPreOperational);  // 0x1029 default
  bool emcy_seen = false;
  for (const Frame& f : others_) {
    hc::NodeId node = 0;
    hc::EmcyMessage m;
    if (hc::DecodeEmcy(f, &node, &m) && m.error_code == hc::kEmcyHeartbeatError) {
      emcy_seen = true;
    }
  }
  EXPECT_TRUE(emcy_seen);
  RunUntil(700'000, true);  // back
  EXPECT_FALSE(slave_.master_heartbeat_lost());
  EXPECT_EQ(lost_calls, 1);
}

}  // namespace
}  // namespace wbcd::test
