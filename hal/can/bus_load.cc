#include "hal/can/bus_load.h"

namespace hal::can {

namespace {
constexpr int kStuffEvery = 4;  // worst case: one stuff bit after every 4 equal bits
}  // namespace

int ClassicFrameBits(std::uint8_t len, bool extended) noexcept {
  const int data_bits = 8 * len;
  const int stuffable = (extended ? 54 : 34) + data_bits;  // SOF through CRC
  const int unstuffed = (extended ? 67 : 47) + data_bits;  // + CRC delimiter, ACK, EOF, IFS
  return unstuffed + (stuffable - 1) / kStuffEvery;
}

double FrameTimeS(const FrameShape& frame, const BitTiming& timing) noexcept {
  if (!frame.fd) return ClassicFrameBits(frame.len, frame.extended) / timing.bitrate_bps;
  const int arbitration = frame.extended ? 36 : 17;  // SOF .. BRS
  const int tail = 12;                               // ACK, ACK delimiter, EOF, IFS
  const int dynamic = 1 + 4 + 8 * frame.len;         // ESI, DLC, data
  const int crc = frame.len <= 16 ? 17 : 21;
  const int fixed_stuff = (4 + crc + kStuffEvery - 1) / kStuffEvery;  // stuff count + CRC
  const int nominal_bits = arbitration + arbitration / kStuffEvery + tail;
  const int data_bits = dynamic + dynamic / kStuffEvery + 4 + crc + fixed_stuff + 1;
  const double data_rate =
      timing.data_bitrate_bps > 0.0 ? timing.data_bitrate_bps : timing.bitrate_bps;
  return nominal_bits / timing.bitrate_bps + data_bits / data_rate;
}

double BusLoad(const std::vector<FrameShape>& frames, double period_s, const BitTiming& timing) {
  double busy_s = 0.0;
  for (const FrameShape& f : frames) busy_s += FrameTimeS(f, timing);
  return busy_s / period_s;
}

}  // namespace hal::can
