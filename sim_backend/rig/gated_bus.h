#pragma once
// A Bus that forwards to another one unless its gate is closed: how the rig silences one node
// (every frame it would send is dropped) and emulates a bus-off of the master's controller (the
// nodes on that bus can no longer reach it) on vcan, where every frame always arrives.

#include "hal/can/bus.h"

namespace rig {

class GatedBus final : public hal::can::Bus {
 public:
  explicit GatedBus(hal::can::Bus* bus) : bus_(bus) {}
  hal::can::SendStatus Send(const hal::can::Frame& frame) noexcept override {
    if (closed_) {
      ++counters_.tx_dropped;
      return hal::can::SendStatus::kOk;  // "sent" into the void: the node does not notice
    }
    ++counters_.tx_frames;
    return bus_->Send(frame);
  }
  hal::can::ReceiveStatus Receive(hal::can::Frame*) noexcept override {
    return hal::can::ReceiveStatus::kEmpty;  // the rig reads the shared socket itself
  }
  const hal::can::BusCounters& counters() const noexcept override { return counters_; }
  bool fd() const noexcept override { return bus_->fd(); }
  void set_closed(bool closed) { closed_ = closed; }
  bool closed() const { return closed_; }

 private:
  hal::can::Bus* bus_;
  hal::can::BusCounters counters_;
  bool closed_ = false;
};

}  // namespace rig
