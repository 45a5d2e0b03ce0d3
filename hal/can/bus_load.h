#pragma once
// The bus-load budget (docs/can.md, "Bus load"): how long each frame occupies the wire, worst-case
// bit stuffing included, and the fraction of a control period a set of frames takes. The daemon
// refuses to start when a bus would exceed its ceiling at the configured rate.
//
// Classical CAN (ISO 11898-1): a standard-id data frame is 47 + 8n bits with the 3-bit
// interframe space, an extended one 67 + 8n; stuffing adds at most floor((g + 8n - 1) / 4) bits
// over the g + 8n bits from SOF to the CRC (g = 34 standard, 54 extended).
// CAN FD: the arbitration phase (SOF to BRS, 17 bits standard / 36 extended) and the ACK, EOF
// and interframe space (12 bits) run at the nominal rate; with BRS the rest runs at the data rate:
// ESI, DLC, the data, the stuff count (4), the CRC (17 bits up to 16 bytes, else 21) with its
// fixed stuff bits (one per 4 bits), and the CRC delimiter. Dynamic stuffing (worst case one bit
// per 4) applies to SOF..data. The estimate is conservative: it charges the worst case to every
// frame.

#include <cstdint>
#include <vector>

namespace hal::can {

struct BitTiming {
  double bitrate_bps = 1e6;       ///< nominal (arbitration) bit rate [bit/s]
  double data_bitrate_bps = 0.0;  ///< CAN FD data-phase bit rate with BRS [bit/s]; 0: no BRS
};

/// One frame of a cycle, as the budget sees it.
struct FrameShape {
  std::uint8_t len = 0;  ///< payload [bytes]
  bool fd = false;
  bool extended = false;
};

/// Worst-case bits of a classical frame on the wire, stuffing and interframe space included.
int ClassicFrameBits(std::uint8_t len, bool extended) noexcept;
/// Worst-case time of one frame on the wire [s].
double FrameTimeS(const FrameShape& frame, const BitTiming& timing) noexcept;
/// Fraction of `period_s` that `frames` (all sent once per period) occupy [0..] (may exceed 1).
double BusLoad(const std::vector<FrameShape>& frames, double period_s, const BitTiming& timing);

}  // namespace hal::can
