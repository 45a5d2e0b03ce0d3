// PDO mapping, process image, Pack / Unpack, and the whole path: a mapping written to the rig's
// slave over SDO, then RPDO + SYNC -> TPDO exchange.

#include <gtest/gtest.h>

#include <optional>

#include "hal/canopen/emcy.h"
#include "hal/canopen/nmt.h"
#include "hal/canopen/pdo.h"
#include "test/hal/canopen/rig_fixture.h"

namespace wbcd::test {
namespace {

namespace hc = hal::canopen;
using hal::can::Frame;
using hc::PdoBinding;
using hc::PdoDirection;
using hc::PdoEntry;
using hc::PdoMapping;
using hc::ProcessImage;
using rig::Access;
using rig::ObjectType;

// CiA 402 CST objects (docs/can-devices.md, "CiA 402 drives", "Objects").
constexpr PdoEntry kControlword{0x6040, 0, 16, false};
constexpr PdoEntry kTargetTorque{0x6071, 0, 16, true};
constexpr PdoEntry kStatusword{0x6041, 0, 16, false};
constexpr PdoEntry kPosition{0x6064, 0, 32, true};
constexpr PdoEntry kTorque{0x6077, 0, 16, true};

TEST(PdoMappingTest, SizesAndLimits) {
  PdoMapping m = PdoMapping::Make(0x185, {kStatusword, kPosition, kTorque});
  EXPECT_EQ(m.bytes(), 8u);
  EXPECT_FALSE(m.fd());
  EXPECT_EQ(m.frame_length(), 8);
  m.Add({0x606C, 0, 32, true});
  EXPECT_EQ(m.bytes(), 12u);
  EXPECT_TRUE(m.fd());
  EXPECT_EQ(m.frame_length(), 12);
  m.Add({0x2000, 0, 8, false});
  EXPECT_EQ(m.frame_length(), 16);  // 13 bytes go in the next FD length
  EXPECT_THROW(m.Add({0x2000, 1, 12, false}), std::invalid_argument);
  PdoMapping full;
  for (int i = 0; i < 16; ++i) full.Add({0x2000, static_cast<std::uint8_t>(i), 32, false});
  EXPECT_EQ(full.bytes(), 64u);
  EXPECT_THROW(full.Add({0x2001, 0, 8, false}), std::length_error);
}

TEST(PdoBindingTest, PackUnpackRoundTripLittleEndianSigned) {
  ProcessImage image;
  PdoBinding tx(PdoMapping::Make(0x185, {kStatusword, kPosition, kTorque}), &image);
  image.set_value(tx.slot(0), 0x1237);
  image.set_value(tx.slot(1), -100000);
  image.set_value(tx.slot(2), -300);
  Frame f;
  tx.Pack(image, &f);
  EXPECT_EQ(f.id, 0x185u);
  ASSERT_EQ(f.len, 8);
  EXPECT_EQ(f.data[0], 0x37);
  EXPECT_EQ(f.data[1], 0x12);
  EXPECT_EQ(tx.saturated(), 0);

  ProcessImage other;
  PdoBinding rx(PdoMapping::Make(0x185, {kStatusword, kPosition, kTorque}), &other);
  ASSERT_TRUE(rx.Unpack(f, &other));
  EXPECT_EQ(other.value(rx.slot(0)), 0x1237);
  EXPECT_EQ(other.value(rx.slot(1)), -100000);
  EXPECT_EQ(other.value(rx.slot(2)), -300);
  EXPECT_EQ(*other.Find(0x6064, 0), rx.slot(1));
  EXPECT_FALSE(other.Find(0x6071, 0).has_value());
}

TEST(PdoBindingTest, OutOfRangeValuesSaturateAndAreCounted) {
  ProcessImage image;
  PdoBinding b(PdoMapping::Make(0x205, {kControlword, kTargetTorque, {0x2000, 0, 8, false}}),
               &image);
  image.set_value(b.slot(0), -1);     // unsigned 16: -> 0
  image.set_value(b.slot(1), 40000);  // signed 16: -> 32767
  image.set_value(b.slot(2), 255);    // in range
  Frame f;
  b.Pack(image, &f);
  EXPECT_EQ(b.saturated(), 2);
  ProcessImage back;
  PdoBinding r(b.mapping(), &back);
  ASSERT_TRUE(r.Unpack(f, &back));
  EXPECT_EQ(back.value(r.slot(0)), 0);
  EXPECT_EQ(back.value(r.slot(1)), 32767);
  EXPECT_EQ(back.value(r.slot(2)), 255);
  image.set_value(b.slot(1), -40000);
  b.Pack(image, &f);
  ASSERT_TRUE(r.Unpack(f, &back));
  EXPECT_EQ(back.value(r.slot(1)), -32768);
  EXPECT_EQ(b.saturated(), 4);
}

TEST(PdoBindingTest, WrongFramesAreRejectedAndNothingApplied) {
  ProcessImage image;
  PdoBinding b(PdoMapping::Make(0x185, {kStatusword, kPosition, kTorque}), &image);
  image.set_value(b.slot(0), 11);
  image.set_value(b.slot(1), 22);
  Frame f;
  f.id = 0x185;
  f.len = 7;  // one byte short
  f.data.fill(0xFF);
  EXPECT_FALSE(b.Unpack(f, &image));
  f.len = 8;
  f.rtr = true;
  EXPECT_FALSE(b.Unpack(f, &image));
  f.rtr = false;
  f.id = 0x186;
  EXPECT_FALSE(b.Unpack(f, &image));
  EXPECT_EQ(b.rejected(), 3);
  EXPECT_EQ(image.value(b.slot(0)), 11);
  EXPECT_EQ(image.value(b.slot(1)), 22);
}

TEST(PdoBindingTest, FdPdoPacksToAnFdFrame) {
  ProcessImage image;
  PdoMapping m = PdoMapping::Make(0x185, {kStatusword, kPosition, kTorque, {0x606C, 0, 32, true}});
  PdoBinding b(m, &image);
  image.set_value(b.slot(3), -7);
  Frame f;
  b.Pack(image, &f);
  EXPECT_TRUE(f.fd);
  EXPECT_EQ(f.len, 12);
  ProcessImage back;
  PdoBinding r(m, &back);
  ASSERT_TRUE(r.Unpack(f, &back));
  EXPECT_EQ(back.value(r.slot(3)), -7);
}

TEST(PdoConfigurationTest, StandardRemappingSequence) {
  const PdoMapping m = PdoMapping::Make(0x285, {kStatusword, kPosition}, 2);
  const auto w = hc::PdoConfigurationWrites(m, 2, PdoDirection::kTpdo);
  ASSERT_EQ(w.size(), 7u);
  EXPECT_EQ(w[0].index, 0x1801);
  EXPECT_EQ(w[0].sub, 1);
  EXPECT_EQ(w[0].value, 0x80000285u);
  EXPECT_EQ(w[1].index, 0x1A01);
  EXPECT_EQ(w[1].sub, 0);
  EXPECT_EQ(w[1].value, 0u);
  EXPECT_EQ(w[1].size, 1);
  EXPECT_EQ(w[2].value, 0x60410010u);
  EXPECT_EQ(w[3].value, 0x60640020u);
  EXPECT_EQ(w[3].sub, 2);
  EXPECT_EQ(w[4].index, 0x1A01);
  EXPECT_EQ(w[4].value, 2u);
  EXPECT_EQ(w[5].index, 0x1801);
  EXPECT_EQ(w[5].sub, 2);
  EXPECT_EQ(w[5].value, 2u);
  EXPECT_EQ(w[6].value, 0x285u);
  EXPECT_EQ(hc::PdoConfigurationWrites(m, 1, PdoDirection::kRpdo)[0].index, 0x1400);
  EXPECT_THROW(hc::PdoConfigurationWrites(m, 5, PdoDirection::kRpdo), std::invalid_argument);
  EXPECT_THROW(hc::PdoConfigurationWrites(PdoMapping{}, 1, PdoDirection::kRpdo),
               std::invalid_argument);
}

// The rig drive: RPDO1 = controlword + target torque, TPDO1 = statusword + position + torque.
class PdoExchangeTest : public RigFixture {
 protected:
  void SetUp() override {
    rig::ObjectDictionary& od = slave_.od();
    od.Add(0x6040, 0, ObjectType::kU16, 0, Access::kReadWrite, true);
    od.Add(0x6071, 0, ObjectType::kI16, 0, Access::kReadWrite, true);
    od.Add(0x6041, 0, ObjectType::kU16, 0, Access::kReadOnly, true);
    od.Add(0x6064, 0, ObjectType::kI32, 0, Access::kReadOnly, true);
    od.Add(0x6077, 0, ObjectType::kI16, 0, Access::kReadOnly, true);
    od.Add(0x6060, 0, ObjectType::kI8, 0);  // not mappable
    slave_.set_on_sync([this](std::int64_t) {
      rig::ObjectDictionary& d = slave_.od();
      d.Set(0x6041, 0, d.Get(0x6040, 0) | 0x0200);
      d.Set(0x6077, 0, d.Get(0x6071, 0));
      d.Set(0x6064, 0, d.Get(0x6071, 0) * 100);
      ++syncs_seen_;
    });
    slave_.PowerOn(0);
    Drain();
  }

  void Configure(const PdoMapping& m, int pdo, PdoDirection dir) {
    const auto writes = hc::PdoConfigurationWrites(m, pdo, dir);
    hc::SdoWriteAll(*master_, kSlaveNode, writes, options_);
  }

  void ConfigureCst() {
    Configure(rpdo_, 1, PdoDirection::kRpdo);
    Configure(tpdo_, 1, PdoDirection::kTpdo);
    MasterSend(hc::MakeNmtCommand(hc::NmtCommand::kStart, kSlaveNode));
    ASSERT_EQ(slave_.state(), hc::NmtState::kOperational);
  }

  /// One cycle: RPDO, SYNC; returns the TPDO the slave answered with (if any).
  std::optional<Frame> Cycle() {
    Frame f;
    rx_.Pack(image_, &f);
    master_->Send(f);
    master_->Send(hc::MakeSync());
    Pump();
    for (const Frame& r : Drain()) {
      if (r.id == tpdo_.cob_id) return r;
    }
    return std::nullopt;
  }

  PdoMapping rpdo_ = PdoMapping::Make(0x205, {kControlword, kTargetTorque});
  PdoMapping tpdo_ = PdoMapping::Make(0x185, {kStatusword, kPosition, kTorque});
  ProcessImage image_;
  PdoBinding rx_{rpdo_, &image_};  // master -> node
  PdoBinding tx_{tpdo_, &image_};  // node -> master
  int syncs_seen_ = 0;
};

TEST_F(PdoExchangeTest, MappingBySdoThenValuesRoundTripOnSync) {
  ConfigureCst();
  EXPECT_TRUE(slave_.rpdo_active(1));
  EXPECT_TRUE(slave_.tpdo_active(1));
  EXPECT_FALSE(slave_.rpdo_active(2));
  EXPECT_EQ(slave_.od().Get(0x1A00, 2), 0x60640020);
  image_.set_value(rx_.slot(0), 0x000F);
  image_.set_value(rx_.slot(1), -250);
  const std::optional<Frame> t = Cycle();
  ASSERT_TRUE(t.has_value());
  ASSERT_TRUE(tx_.Unpack(*t, &image_));
  EXPECT_EQ(image_.value(*image_.Find(0x6041, 0)), 0x020F);
  EXPECT_EQ(image_.value(*image_.Find(0x6064, 0)), -25000);
  EXPECT_EQ(image_.value(*image_.Find(0x6077, 0)), -250);
  EXPECT_EQ(slave_.counters().rpdos, 1);
  EXPECT_EQ(slave_.counters().tpdos, 1);
  EXPECT_EQ(syncs_seen_, 1);
}

TEST_F(PdoExchangeTest, SaturatedCommandIsClampedAndCounted) {
  ConfigureCst();
  image_.set_value(rx_.slot(1), 100000);
  const std::optional<Frame> t = Cycle();
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(rx_.saturated(), 1);
  EXPECT_EQ(slave_.od().Get(0x6071, 0), 32767);
  ASSERT_TRUE(tx_.Unpack(*t, &image_));
  EXPECT_EQ(image_.value(*image_.Find(0x6077, 0)), 32767);
}

TEST_F(PdoExchangeTest, WrongLengthRpdoIsRejectedWithEmcy) {
  ConfigureCst();
  slave_.od().Set(0x6071, 0, 77);
  Frame bad;
  bad.id = 0x205;
  bad.len = 3;
  MasterSend(bad);
  EXPECT_EQ(slave_.counters().rpdo_rejected, 1);
  EXPECT_EQ(slave_.od().Get(0x6071, 0), 77);  // not partially applied
  const auto frames = Drain();
  ASSERT_EQ(frames.size(), 1u);
  hc::NodeId node = 0;
  hc::EmcyMessage emcy;
  ASSERT_TRUE(hc::DecodeEmcy(frames[0], &node, &emcy));
  EXPECT_EQ(node, kSlaveNode);
  EXPECT_EQ(emcy.error_code, hc::kEmcyPdoLengthError);
}

TEST_F(PdoExchangeTest, WrongLengthTpdoIsRejectedByTheMaster) {
  ConfigureCst();
  std::optional<Frame> t = Cycle();
  ASSERT_TRUE(t.has_value());
  image_.set_value(*image_.Find(0x6064, 0), 4242);
  t->len = 6;
  EXPECT_FALSE(tx_.Unpack(*t, &image_));
  EXPECT_EQ(tx_.rejected(), 1);
  EXPECT_EQ(image_.value(*image_.Find(0x6064, 0)), 4242);
}

TEST_F(PdoExchangeTest, NoPdosBeforeNmtStart) {
  Configure(rpdo_, 1, PdoDirection::kRpdo);
  Configure(tpdo_, 1, PdoDirection::kTpdo);
  EXPECT_EQ(slave_.state(), hc::NmtState::kPreOperational);
  image_.set_value(rx_.slot(1), 5);
  EXPECT_FALSE(Cycle().has_value());
  EXPECT_EQ(slave_.od().Get(0x6071, 0), 0);
  EXPECT_EQ(syncs_seen_, 0);
}

TEST_F(PdoExchangeTest, TransmissionTypeTwoSendsEverySecondSync) {
  tpdo_.transmission_type = 2;
  ConfigureCst();
  int sent = 0;
  for (int i = 0; i < 6; ++i) sent += Cycle().has_value() ? 1 : 0;
  EXPECT_EQ(sent, 3);
  EXPECT_EQ(syncs_seen_, 6);
}

TEST_F(PdoExchangeTest, MappingAbortsOfTheSlave) {
  auto expect_abort = [&](std::uint32_t code, auto&& f) {
    try {
      f();
      ADD_FAILURE() << "no abort";
    } catch (const hc::SdoError& e) {
      EXPECT_EQ(e.abort_code(), code) << e.what();
    }
  };
  // Object not mappable (0x6060 is not mappable).
  expect_abort(hc::kSdoAbortCannotMap, [&] {
    Configure(PdoMapping::Make(0x205, {{0x6060, 0, 8, true}}), 1, PdoDirection::kRpdo);
  });
  // Object width not the mapped width.
  expect_abort(hc::kSdoAbortCannotMap, [&] {
    Configure(PdoMapping::Make(0x205, {{0x6071, 0, 32, true}}), 1, PdoDirection::kRpdo);
  });
  // 12 bytes do not fit a classical PDO.
  expect_abort(hc::kSdoAbortPdoLength, [&] {
    Configure(PdoMapping::Make(0x185, {kPosition, kPosition, kPosition}), 1, PdoDirection::kTpdo);
  });
  // The mapping of a valid PDO cannot change: enable, then write sub 0 directly.
  Configure(rpdo_, 1, PdoDirection::kRpdo);
  expect_abort(hc::kSdoAbortDeviceState, [&] {
    hc::SdoWriteValue<std::uint8_t>(*master_, kSlaveNode, 0x1600, 0, 1, options_);
  });
  // Entries change only while sub 0 is 0.
  hc::SdoWriteValue<std::uint32_t>(*master_, kSlaveNode, 0x1400, 1, 0x80000205, options_);
  expect_abort(hc::kSdoAbortDeviceState, [&] {
    hc::SdoWriteValue<std::uint32_t>(*master_, kSlaveNode, 0x1600, 1, 0x60400010, options_);
  });
  // More entries than the object has.
  expect_abort(hc::kSdoAbortValueRange, [&] {
    hc::SdoWriteValue<std::uint8_t>(*master_, kSlaveNode, 0x1600, 0, 9, options_);
  });
}

}  // namespace
}  // namespace wbcd::test
