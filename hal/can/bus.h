#pragma once
// hal::can::Bus: one CAN interface as the CAN backend and the rig see it. Two implementations:
// SocketCanBus (hal/can/socketcan_bus.h, a raw socket on can0 / vcan0) and MemoryBus
// (hal/can/memory_bus.h, in-process, for unit tests).
//
// Send and Receive are tick-path calls: non-blocking, noexcept, no allocation. A frame the kernel
// (or the memory bus) cannot queue is dropped and counted (tx_dropped), never retried: a retry
// sleep in the tick would cost the period (docs/can.md, "Transport details").

#include <cstdint>

#include "hal/can/frame.h"

namespace hal::can {

enum class SendStatus : std::uint8_t {
  kOk = 0,
  kDropped,  ///< the transmit queue is full (ENOBUFS, EAGAIN): frame dropped and counted
  kDown,     ///< the interface is down or gone (ENETDOWN, ENODEV)
  kInvalid,  ///< not a frame this bus can send (length, FD on a classical bus, id range)
  kError,    ///< any other error of the socket
};

enum class ReceiveStatus : std::uint8_t {
  kFrame = 0,  ///< *frame holds a data, remote or error frame
  kEmpty,      ///< nothing queued now
  kError,      ///< the socket failed (the interface went away)
};

/// Counters since the bus was opened [-]. Monotonic; read by the LCM thread through a snapshot.
struct BusCounters {
  std::int64_t rx_frames = 0;     ///< data and remote frames received
  std::int64_t tx_frames = 0;     ///< frames queued for sending
  std::int64_t tx_dropped = 0;    ///< frames dropped because the queue was full (ENOBUFS)
  std::int64_t error_frames = 0;  ///< error frames received
  std::int64_t rx_malformed = 0;  ///< reads that were not a whole CAN or CAN FD frame
  std::int64_t rx_overflow = 0;   ///< frames the kernel dropped for this socket (SO_RXQ_OVFL)
};

const char* ToString(SendStatus status) noexcept;
const char* ToString(ReceiveStatus status) noexcept;

class Bus {
 public:
  virtual ~Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  /// Queues `frame` for sending; never blocks.
  virtual SendStatus Send(const Frame& frame) noexcept = 0;
  /// Takes the oldest received frame, if any; never blocks.
  virtual ReceiveStatus Receive(Frame* frame) noexcept = 0;
  virtual const BusCounters& counters() const noexcept = 0;
  /// Whether this bus carries CAN FD frames.
  virtual bool fd() const noexcept = 0;
  /// A file descriptor that poll() reports readable when a frame is queued, or -1 (the
  /// in-memory bus): lets a reader wait for frames on several buses at once.
  virtual int poll_fd() const noexcept { return -1; }

 protected:
  Bus() = default;
};

}  // namespace hal::can
