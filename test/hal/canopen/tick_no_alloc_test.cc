// What the control tick calls allocates nothing: Pack, Unpack, heartbeat Observe / Check / Due,
// EMCY decode, the NMT / heartbeat / SYNC frame makers, the SDO state machine.

#include <gtest/gtest.h>

#include <type_traits>

#include "hal/can/memory_bus.h"
#include "hal/canopen/emcy.h"
#include "hal/canopen/heartbeat.h"
#include "hal/canopen/nmt.h"
#include "hal/canopen/pdo.h"
#include "hal/canopen/sdo_client.h"
#include "test/support/no_alloc_guard.h"

namespace hal::canopen {
namespace {

using hal::can::Frame;

static_assert(noexcept(std::declval<PdoBinding&>().Pack(std::declval<const ProcessImage&>(),
                                                        nullptr)));
static_assert(noexcept(std::declval<PdoBinding&>().Unpack(std::declval<const Frame&>(), nullptr)));
static_assert(noexcept(std::declval<HeartbeatConsumer&>().Observe(std::declval<const Frame&>())));
static_assert(noexcept(std::declval<HeartbeatConsumer&>().Check(0)));
static_assert(noexcept(DecodeEmcy(std::declval<const Frame&>(), nullptr, nullptr)));
static_assert(noexcept(MakeSync()));

TEST(TickNoAllocTest, TickPathDoesNotAllocate) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "sanitizer build";
  ProcessImage image;
  PdoBinding rx(PdoMapping::Make(0x205, {{0x6040, 0, 16, false}, {0x6071, 0, 16, true}}), &image);
  PdoBinding tx(PdoMapping::Make(0x185, {{0x6041, 0, 16, false}, {0x6064, 0, 32, true}}), &image);
  HeartbeatConsumer consumer;
  consumer.Add(5, 100'000);
  consumer.Start(0);
  HeartbeatProducer producer(0x7F, 10'000);
  hal::can::MemoryBusNetwork network;
  network.set_record_sent(false);
  hal::can::MemoryEndpoint* bus = network.AddEndpoint();
  SdoClient sdo(bus, 5);

  Frame tpdo;
  tpdo.id = 0x185;
  tpdo.len = 6;
  Frame emcy = MakeEmcy(5, EmcyMessage{0x2310, 1, {}});
  std::int64_t sum = 0;
  {
    wbcd::test::NoAllocGuard guard;
    for (int i = 0; i < 100; ++i) {
      image.set_value(rx.slot(1), i * 1000);
      Frame f;
      rx.Pack(image, &f);
      sum += f.len;
      sum += tx.Unpack(tpdo, &image) ? 1 : 0;
      sum += consumer.Observe(MakeHeartbeat(5, NmtState::kOperational)) ? 1 : 0;
      sum += consumer.Check(i * 1000);
      sum += producer.Due(i * 1000).has_value() ? 1 : 0;
      NodeId node = 0;
      EmcyMessage m;
      sum += DecodeEmcy(emcy, &node, &m) ? 1 : 0;
      sum += MakeSync().len + MakeNmtCommand(NmtCommand::kStart, 0).len;
    }
    sdo.StartUpload(0x1000, 0, 0, 1000);
    Frame resp;
    resp.id = 0x585;
    resp.len = 8;
    resp.data = {0x43, 0x00, 0x10, 0x00, 1, 2, 3, 4};
    sum += sdo.OnFrame(resp, 1) ? 1 : 0;
    sum += static_cast<int>(sdo.Poll(2));
    EXPECT_EQ(guard.count(), 0);
  }
  EXPECT_GT(sum, 0);
  EXPECT_EQ(sdo.result(), SdoResult::kDone);
  EXPECT_EQ(sdo.data().size(), 4u);
}

}  // namespace
}  // namespace hal::canopen
