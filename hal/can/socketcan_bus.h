#pragma once
// SocketCanBus: a raw CAN socket (PF_CAN, SOCK_RAW, CAN_RAW) on one interface, as the robot's
// can0..canN and the rig's vcan use it (docs/can.md, "Transport details"):
// - non-blocking (O_NONBLOCK): Send and Receive never wait;
// - exact-id receive filters (the TPDO, EMCY, heartbeat and SDO-response ids of this bus's
//   nodes), so the kernel drops everything else before it reaches the tick;
// - error frames on (bus-off, restarted, controller and protocol errors, TX timeout, no ACK);
// - kernel receive time stamps (SO_TIMESTAMP), converted to CLOCK_MONOTONIC;
// - the kernel's per-socket drop counter (SO_RXQ_OVFL) in BusCounters::rx_overflow;
// - ENOBUFS / EAGAIN on send: the frame is dropped and counted, never retried;
// - optional CAN FD (CAN_RAW_FD_FRAMES; the interface's MTU must be CANFD_MTU).
// Open() is start-up code: it throws CanOpenError naming the interface and the failing call.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "hal/can/bus.h"
#include "hal/can/unique_fd.h"

namespace hal::can {

class CanOpenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SocketCanOptions {
  std::string interface;                  ///< e.g. "can0", "vcan0"
  std::vector<std::uint32_t> accept_ids;  ///< standard ids to receive; empty: receive all
  bool receive_errors = true;             ///< error frames (CAN_RAW_ERR_FILTER)
  bool fd = false;                        ///< CAN FD frames
  bool receive_own = false;               ///< also receive this socket's own frames (tests)
  int receive_buffer_bytes = 0;           ///< SO_RCVBUF; 0 keeps the kernel's default
};

class SocketCanBus final : public Bus {
 public:
  /// Opens and binds the socket. Throws CanOpenError.
  explicit SocketCanBus(SocketCanOptions options);
  ~SocketCanBus() override;

  SendStatus Send(const Frame& frame) noexcept override;
  ReceiveStatus Receive(Frame* frame) noexcept override;
  /// Writes an error frame as if this interface's controller had raised it: the test rig's way to
  /// emulate bus-off and restarts on vcan, which has no controller (docs/can.md). Not for use on
  /// a real bus.
  SendStatus InjectErrorFrame(const Frame& error_frame) noexcept;
  const BusCounters& counters() const noexcept override { return counters_; }
  bool fd() const noexcept override { return options_.fd; }
  int poll_fd() const noexcept override { return fd_.get(); }
  const std::string& interface() const { return options_.interface; }
  /// The socket, for poll() by processes that wait for frames (the rig).
  int fd_handle() const { return fd_.get(); }

 private:
  SocketCanOptions options_;
  UniqueFd fd_;
  BusCounters counters_;
  std::uint32_t kernel_drops_ = 0;  // last SO_RXQ_OVFL value
  alignas(8) unsigned char control_[128];
};

}  // namespace hal::can
