#pragma once
// An in-memory CAN medium for unit tests: endpoints joined to one MemoryBusNetwork see each
// other's frames like nodes on one wire (a sender does not receive its own frames, as with
// SocketCAN's default). Single-threaded: send and receive from one thread. Each endpoint's
// receive queue has a fixed capacity; a frame that does not fit is counted in rx_overflow.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "hal/can/bus.h"

namespace hal::can {

class MemoryBusNetwork;

struct MemoryEndpointOptions {
  /// Exact identifiers this endpoint receives (standard ids); empty: every data frame.
  std::vector<std::uint32_t> accept_ids;
  bool receive_errors = true;      ///< receive error frames
  bool fd = false;                 ///< may send and receive CAN FD frames
  std::size_t rx_capacity = 4096;  ///< receive queue length [frames]
};

class MemoryEndpoint final : public Bus {
 public:
  SendStatus Send(const Frame& frame) noexcept override;
  ReceiveStatus Receive(Frame* frame) noexcept override;
  const BusCounters& counters() const noexcept override { return counters_; }
  bool fd() const noexcept override { return options_.fd; }

  /// Test hooks: while blocked every Send is a kDropped (a full queue); while down a kDown.
  void set_tx_blocked(bool blocked) { tx_blocked_ = blocked; }
  void set_down(bool down) { down_ = down; }
  /// Frames waiting in the receive queue [-].
  std::size_t pending() const { return count_; }

 private:
  friend class MemoryBusNetwork;
  MemoryEndpoint(MemoryBusNetwork* network, MemoryEndpointOptions options);
  bool Accepts(const Frame& frame) const noexcept;
  void Deliver(const Frame& frame) noexcept;

  MemoryBusNetwork* network_;
  MemoryEndpointOptions options_;
  std::vector<Frame> ring_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  BusCounters counters_;
  bool tx_blocked_ = false;
  bool down_ = false;
};

class MemoryBusNetwork {
 public:
  /// The time stamped on delivered frames [us]; tests advance it.
  void set_now_us(std::int64_t now_us) { now_us_ = now_us; }
  std::int64_t now_us() const { return now_us_; }

  /// A new endpoint on this network; owned by the network, valid while it lives.
  MemoryEndpoint* AddEndpoint(MemoryEndpointOptions options = {});
  /// Delivers an error frame (as a controller would raise it) to every endpoint that takes them.
  void InjectErrorFrame(const Frame& error_frame);
  /// Every frame sent on the network so far, in order (for assertions). Recording allocates:
  /// switch it off in tests that check the tick allocates nothing.
  const std::vector<Frame>& sent() const { return sent_; }
  void set_record_sent(bool record) { record_sent_ = record; }
  void ClearSent() { sent_.clear(); }

 private:
  friend class MemoryEndpoint;
  void Broadcast(const MemoryEndpoint* from, const Frame& frame) noexcept;

  std::vector<std::unique_ptr<MemoryEndpoint>> endpoints_;
  std::vector<Frame> sent_;
  std::int64_t now_us_ = 0;
  bool record_sent_ = true;
};

}  // namespace hal::can
