// libFuzzer target for the CAN frame decoders (docs/can.md): the input is a stream of frames, each
// a 4-byte header (flags, id high, id low, length) and up to 64 data bytes. Every frame goes
// through everything that reads frames off a bus: the error-frame, NMT, heartbeat, EMCY and
// SYNC decoders, the heartbeat consumer, a TPDO binding, an SDO client in the middle of an
// upload, and a CANopen slave (NMT, SDO server, RPDOs). Malformed frames must be counted and
// ignored: a crash, a sanitizer report or a broken invariant (below) is a finding.
//
// Built and run by scripts/fuzz-can (clang, -fsanitize=fuzzer,address,undefined).

#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "hal/can/error_frame.h"
#include "hal/can/memory_bus.h"
#include "hal/canopen/emcy.h"
#include "hal/canopen/heartbeat.h"
#include "hal/canopen/nmt.h"
#include "hal/canopen/pdo.h"
#include "hal/canopen/sdo_client.h"
#include "sim_backend/rig/canopen_slave.h"

namespace {

using hal::can::Frame;

void Check(bool ok) {
  if (!ok) std::abort();
}

struct Harness {
  hal::can::MemoryBusNetwork net;
  hal::can::MemoryEndpoint* master_bus;
  hal::can::MemoryEndpoint* slave_bus;
  hal::canopen::ProcessImage image;
  hal::canopen::PdoBinding tpdo{
      hal::canopen::PdoMapping::Make(0x185, {{0x6041, 0, 16, false}, {0x6064, 0, 32, true}}),
      &image};
  hal::canopen::HeartbeatConsumer consumer;
  hal::canopen::SdoClient sdo;
  rig::CanopenSlave slave;

  Harness()
      : master_bus(MakeEndpoint(&net, 64)),
        slave_bus(MakeEndpoint(&net, 64)),
        sdo(master_bus, 5),
        slave(slave_bus, 5) {
    net.set_record_sent(false);
    consumer.Add(5, 100000);
    consumer.Start(0);
    slave.od().Add(0x6041, 0, rig::ObjectType::kU16, 0x27, rig::Access::kReadOnly, true);
    slave.od().Add(0x6040, 0, rig::ObjectType::kU16, 0, rig::Access::kReadWrite, true);
    slave.od().AddString(0x2000, 0, "a string longer than seven bytes");
    slave.PowerOn(0);
  }
  static hal::can::MemoryEndpoint* MakeEndpoint(hal::can::MemoryBusNetwork* n, std::size_t cap) {
    hal::can::MemoryEndpointOptions o;
    o.rx_capacity = cap;
    o.fd = true;
    return n->AddEndpoint(o);
  }
};

void Feed(Harness& h, const Frame& f, std::int64_t now_us) {
  hal::can::ErrorFrameInfo err;
  if (hal::can::DecodeErrorFrame(f, &err)) {
    Check(f.error && f.len == 8);
    static_cast<void>(hal::can::NextBusState(hal::can::BusState::kErrorActive, err));
  }
  hal::canopen::NmtCommandMessage nmt;
  if (hal::canopen::DecodeNmtCommand(f, &nmt)) Check(f.id == 0 && !f.error);
  hal::canopen::HeartbeatMessage hb;
  if (hal::canopen::DecodeHeartbeat(f, &hb)) Check(hb.node >= 1 && hb.node <= 127);
  hal::canopen::NodeId node = 0;
  hal::canopen::EmcyMessage emcy;
  if (hal::canopen::DecodeEmcy(f, &node, &emcy)) Check(f.len == 8);
  static_cast<void>(hal::canopen::IsSync(f));
  static_cast<void>(h.consumer.Observe(f));
  static_cast<void>(h.consumer.Check(now_us));
  const std::int64_t before = h.image.value(h.tpdo.slot(0));
  if (!h.tpdo.Unpack(f, &h.image)) Check(h.image.value(h.tpdo.slot(0)) == before);
  if (h.sdo.result() != hal::canopen::SdoResult::kInProgress) {
    h.sdo.StartUpload(0x2000, 0, now_us, 1000000);
  }
  static_cast<void>(h.sdo.OnFrame(f, now_us));
  static_cast<void>(h.sdo.Poll(now_us));
  static_cast<void>(h.slave.Process(f, now_us));
  h.slave.Tick(now_us);
  // Drain both ends (the slave's answers, the client's requests): bounded queues.
  Frame out;
  while (h.master_bus->Receive(&out) == hal::can::ReceiveStatus::kFrame) {
    static_cast<void>(h.sdo.OnFrame(out, now_us));
  }
  while (h.slave_bus->Receive(&out) == hal::can::ReceiveStatus::kFrame) {
    static_cast<void>(h.slave.Process(out, now_us));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Harness* h = new Harness();  // one bus world for the whole run, as on the robot
  std::int64_t now_us = 0;
  std::size_t i = 0;
  while (i + 4 <= size) {
    Frame f;
    const std::uint8_t flags = data[i];
    f.extended = (flags & 1) != 0;
    f.rtr = (flags & 2) != 0;
    f.fd = (flags & 4) != 0;
    f.brs = (flags & 8) != 0;
    f.error = (flags & 16) != 0;
    f.id = (static_cast<std::uint32_t>(data[i + 1]) << 8 | data[i + 2]) &
           (f.extended ? hal::can::kExtendedIdMask : 0x7FFu);
    // Any length byte, also the invalid ones (a broken driver): clamped to the buffer only.
    f.len = data[i + 3] > hal::can::kMaxFdLength ? hal::can::kMaxFdLength : data[i + 3];
    i += 4;
    for (std::uint8_t k = 0; k < f.len && i < size; ++k) f.data[k] = data[i++];
    now_us += 1000;
    f.stamp_us = now_us;
    Feed(*h, f, now_us);
  }
  return 0;
}
