#include "hal/can/memory_bus.h"

#include <algorithm>

namespace hal::can {

MemoryEndpoint::MemoryEndpoint(MemoryBusNetwork* network, MemoryEndpointOptions options)
    : network_(network), options_(std::move(options)), ring_(options_.rx_capacity) {}

SendStatus MemoryEndpoint::Send(const Frame& frame) noexcept {
  if (down_) return SendStatus::kDown;
  if (frame.error || !IsValidLength(frame.len, frame.fd) || (frame.fd && !options_.fd) ||
      (frame.fd && frame.rtr) || frame.id > (frame.extended ? kExtendedIdMask : kStandardIdMask)) {
    return SendStatus::kInvalid;
  }
  if (tx_blocked_) {
    ++counters_.tx_dropped;
    return SendStatus::kDropped;
  }
  ++counters_.tx_frames;
  network_->Broadcast(this, frame);
  return SendStatus::kOk;
}

ReceiveStatus MemoryEndpoint::Receive(Frame* frame) noexcept {
  if (count_ == 0) return ReceiveStatus::kEmpty;
  *frame = ring_[head_];
  head_ = (head_ + 1) % ring_.size();
  --count_;
  if (frame->error) {
    ++counters_.error_frames;
  } else {
    ++counters_.rx_frames;
  }
  return ReceiveStatus::kFrame;
}

bool MemoryEndpoint::Accepts(const Frame& frame) const noexcept {
  if (frame.error) return options_.receive_errors;
  if (frame.fd && !options_.fd) return false;
  if (options_.accept_ids.empty()) return true;
  if (frame.extended) return false;
  return std::find(options_.accept_ids.begin(), options_.accept_ids.end(), frame.id) !=
         options_.accept_ids.end();
}

void MemoryEndpoint::Deliver(const Frame& frame) noexcept {
  if (!Accepts(frame)) return;
  if (count_ == ring_.size()) {
    ++counters_.rx_overflow;
    return;
  }
  Frame& slot = ring_[(head_ + count_) % ring_.size()];
  slot = frame;
  slot.stamp_us = network_->now_us();
  ++count_;
}

MemoryEndpoint* MemoryBusNetwork::AddEndpoint(MemoryEndpointOptions options) {
  endpoints_.push_back(
      std::unique_ptr<MemoryEndpoint>(new MemoryEndpoint(this, std::move(options))));
  return endpoints_.back().get();
}

void MemoryBusNetwork::InjectErrorFrame(const Frame& error_frame) {
  Frame f = error_frame;
  f.error = true;
  for (auto& e : endpoints_) e->Deliver(f);
}

void MemoryBusNetwork::Broadcast(const MemoryEndpoint* from, const Frame& frame) noexcept {
  if (record_sent_) sent_.push_back(frame);
  for (auto& e : endpoints_) {
    if (e.get() != from) e->Deliver(frame);
  }
}

}  // namespace hal::can
