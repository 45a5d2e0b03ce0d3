#include "hal/canopen/sdo_client.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "hal/canopen/little_endian.h"

namespace hal::canopen {

using hal::can::Frame;

const char* ToString(SdoResult result) noexcept {
  switch (result) {
    case SdoResult::kIdle:
      return "idle";
    case SdoResult::kInProgress:
      return "in progress";
    case SdoResult::kDone:
      return "done";
    case SdoResult::kAborted:
      return "aborted";
    case SdoResult::kTimedOut:
      return "timed out";
  }
  return "?";
}

SdoClient::SdoClient(hal::can::Bus* bus, NodeId server) : bus_(bus), server_(server) {
  if (bus == nullptr) throw std::invalid_argument("SdoClient: null bus");
  if (!IsValidNodeId(server)) {
    throw std::invalid_argument("SdoClient: node id " + std::to_string(server) +
                                " is not in 1..127");
  }
}

Frame SdoClient::RequestFrame() const noexcept {
  Frame f;
  f.id = SdoRequestCobId(server_);
  f.len = kSdoLength;
  StoreLittleEndian(index_, &f.data[1], 2);
  f.data[3] = sub_;
  return f;
}

void SdoClient::Send(const Frame& frame, std::int64_t now_us) noexcept {
  last_send_status_ = bus_->Send(frame);
  if (last_send_status_ != hal::can::SendStatus::kOk) ++send_failures_;
  deadline_us_ = now_us + timeout_us_;
}

bool SdoClient::StartDownload(std::uint16_t index, std::uint8_t sub,
                              std::span<const std::uint8_t> data, std::int64_t now_us,
                              std::int64_t timeout_us) noexcept {
  if (result_ == SdoResult::kInProgress || data.size() > kSdoMaxBytes) return false;
  index_ = index;
  sub_ = sub;
  timeout_us_ = timeout_us;
  abort_code_ = 0;
  aborted_by_server_ = false;
  std::copy(data.begin(), data.end(), buffer_.begin());
  size_ = data.size();
  offset_ = 0;
  toggle_ = false;
  last_segment_ = false;
  result_ = SdoResult::kInProgress;
  phase_ = Phase::kDownloadInitiate;

  Frame f = RequestFrame();
  if (size_ >= 1 && size_ <= kSdoExpeditedMax) {
    // Expedited, size indicated: ccs=1, n = 4 - size bytes without data, e=1, s=1.
    const auto n = static_cast<std::uint8_t>(kSdoExpeditedMax - size_);
    f.data[0] = static_cast<std::uint8_t>((kSdoCcsInitiateDownload << 5) | (n << 2) | 0x03);
    std::copy(data.begin(), data.end(), f.data.begin() + 4);
    offset_ = size_;
  } else {
    // Segmented, size indicated: ccs=1, e=0, s=1, bytes 4..7 = size.
    f.data[0] = static_cast<std::uint8_t>((kSdoCcsInitiateDownload << 5) | 0x01);
    StoreLittleEndian(size_, &f.data[4], 4);
  }
  Send(f, now_us);
  return true;
}

bool SdoClient::StartUpload(std::uint16_t index, std::uint8_t sub, std::int64_t now_us,
                            std::int64_t timeout_us) noexcept {
  if (result_ == SdoResult::kInProgress) return false;
  index_ = index;
  sub_ = sub;
  timeout_us_ = timeout_us;
  abort_code_ = 0;
  aborted_by_server_ = false;
  size_ = 0;
  expected_ = 0;
  indicated_ = false;
  toggle_ = false;
  result_ = SdoResult::kInProgress;
  phase_ = Phase::kUploadInitiate;
  Frame f = RequestFrame();
  f.data[0] = kSdoCcsInitiateUpload << 5;
  Send(f, now_us);
  return true;
}

void SdoClient::SendDownloadSegment(std::int64_t now_us) noexcept {
  const std::size_t left = size_ - offset_;
  const std::size_t n = std::min<std::size_t>(left, kSdoSegmentMax);
  last_segment_ = (offset_ + n == size_);
  Frame f;
  f.id = SdoRequestCobId(server_);
  f.len = kSdoLength;
  // ccs=0, t, n = bytes without data (3 bits), c = no more segments.
  f.data[0] = static_cast<std::uint8_t>((kSdoCcsDownloadSegment << 5) | (toggle_ ? 0x10 : 0) |
                                        ((kSdoSegmentMax - n) << 1) | (last_segment_ ? 1 : 0));
  std::copy_n(buffer_.begin() + offset_, n, f.data.begin() + 1);
  offset_ += n;
  phase_ = Phase::kDownloadSegment;
  Send(f, now_us);
}

void SdoClient::SendUploadSegmentRequest(std::int64_t now_us) noexcept {
  Frame f;
  f.id = SdoRequestCobId(server_);
  f.len = kSdoLength;
  f.data[0] = static_cast<std::uint8_t>((kSdoCcsUploadSegment << 5) | (toggle_ ? 0x10 : 0));
  phase_ = Phase::kUploadSegment;
  Send(f, now_us);
}

void SdoClient::Finish(SdoResult result) noexcept {
  result_ = result;
  phase_ = Phase::kNone;
}

void SdoClient::ClientAbort(std::uint32_t code) noexcept {
  last_send_status_ = bus_->Send(MakeSdoAbort(SdoRequestCobId(server_), index_, sub_, code));
  if (last_send_status_ != hal::can::SendStatus::kOk) ++send_failures_;
  abort_code_ = code;
  aborted_by_server_ = false;
  Finish(SdoResult::kAborted);
}

void SdoClient::Abort(std::uint32_t code) noexcept {
  if (result_ == SdoResult::kInProgress) ClientAbort(code);
}

bool SdoClient::OnFrame(const Frame& frame, std::int64_t now_us) noexcept {
  if (result_ != SdoResult::kInProgress || frame.extended || frame.error ||
      frame.id != SdoResponseCobId(server_)) {
    return false;
  }
  if (frame.rtr || frame.len != kSdoLength) {
    ++malformed_;  // on our channel but not an SDO frame: ignore, the timeout still runs
    return true;
  }
  const std::uint8_t b0 = frame.data[0];
  const std::uint8_t scs = b0 >> 5;
  if (scs == kSdoCsAbort) {
    abort_code_ = static_cast<std::uint32_t>(LoadLittleEndian(&frame.data[4], 4));
    aborted_by_server_ = true;
    Finish(SdoResult::kAborted);
    return true;
  }
  const auto mux_index = static_cast<std::uint16_t>(LoadLittleEndian(&frame.data[1], 2));
  const bool mux_ok = mux_index == index_ && frame.data[3] == sub_;

  switch (phase_) {
    case Phase::kDownloadInitiate:
      if (scs != kSdoScsInitiateDownload) return ClientAbort(kSdoAbortCommandSpecifier), true;
      if (!mux_ok) return ClientAbort(kSdoAbortGeneral), true;
      if (offset_ == size_ && size_ != 0) {
        Finish(SdoResult::kDone);  // expedited: confirmed
      } else {
        SendDownloadSegment(now_us);
      }
      return true;

    case Phase::kDownloadSegment: {
      if (scs != kSdoScsDownloadSegment) return ClientAbort(kSdoAbortCommandSpecifier), true;
      const bool t = (b0 & 0x10) != 0;
      if (t != toggle_) return ClientAbort(kSdoAbortToggleBit), true;
      if (last_segment_) {
        Finish(SdoResult::kDone);
      } else {
        toggle_ = !toggle_;
        SendDownloadSegment(now_us);
      }
      return true;
    }

    case Phase::kUploadInitiate: {
      if (scs != kSdoScsInitiateUpload) return ClientAbort(kSdoAbortCommandSpecifier), true;
      if (!mux_ok) return ClientAbort(kSdoAbortGeneral), true;
      const bool expedited = (b0 & 0x02) != 0;
      const bool size_indicated = (b0 & 0x01) != 0;
      if (expedited) {
        // n (bits 3..2) counts the bytes of 4..7 without data; without s the size is 4.
        size_ = size_indicated ? kSdoExpeditedMax - ((b0 >> 2) & 0x03) : kSdoExpeditedMax;
        std::copy_n(frame.data.begin() + 4, size_, buffer_.begin());
        Finish(SdoResult::kDone);
        return true;
      }
      indicated_ = size_indicated;
      expected_ = size_indicated ? LoadLittleEndian(&frame.data[4], 4) : 0;
      if (indicated_ && expected_ > kSdoMaxBytes) return ClientAbort(kSdoAbortOutOfMemory), true;
      toggle_ = false;
      SendUploadSegmentRequest(now_us);
      return true;
    }

    case Phase::kUploadSegment: {
      if (scs != kSdoScsUploadSegment) return ClientAbort(kSdoAbortCommandSpecifier), true;
      const bool t = (b0 & 0x10) != 0;
      if (t != toggle_) return ClientAbort(kSdoAbortToggleBit), true;
      const std::size_t n = kSdoSegmentMax - ((b0 >> 1) & 0x07);
      const bool last = (b0 & 0x01) != 0;
      if (size_ + n > kSdoMaxBytes || (indicated_ && size_ + n > expected_)) {
        return ClientAbort(indicated_ ? kSdoAbortLengthMismatch : kSdoAbortOutOfMemory), true;
      }
      std::copy_n(frame.data.begin() + 1, n, buffer_.begin() + size_);
      size_ += n;
      if (!last) {
        toggle_ = !toggle_;
        SendUploadSegmentRequest(now_us);
        return true;
      }
      if (indicated_ && size_ != expected_) return ClientAbort(kSdoAbortLengthMismatch), true;
      Finish(SdoResult::kDone);
      return true;
    }

    case Phase::kNone:
      break;
  }
  return false;
}

SdoResult SdoClient::Poll(std::int64_t now_us) noexcept {
  if (result_ == SdoResult::kInProgress && now_us > deadline_us_) {
    ClientAbort(kSdoAbortTimeout);
    result_ = SdoResult::kTimedOut;
  }
  return result_;
}

SdoError::SdoError(const std::string& what, NodeId node, std::uint16_t index, std::uint8_t sub,
                   std::uint32_t abort_code, bool timed_out)
    : std::runtime_error(what),
      node_(node),
      index_(index),
      sub_(sub),
      abort_code_(abort_code),
      timed_out_(timed_out) {}

namespace {

std::int64_t NowUs(const SdoOptions& options) {
  return options.clock != nullptr ? options.clock->NowUs() : hal::MonotonicUs();
}

std::string Where(const char* op, NodeId node, std::uint16_t index, std::uint8_t sub) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "SDO %s of node %u object 0x%04X:%02X", op,
                static_cast<unsigned>(node), static_cast<unsigned>(index),
                static_cast<unsigned>(sub));
  return buf;
}

// Runs a started transfer to its end: pumps the rig (idle), reads the bus, sleeps briefly.
void RunTransfer(hal::can::Bus& bus, SdoClient& client, const char* op, const SdoOptions& options) {
  const NodeId node = client.server();
  for (;;) {
    if (options.idle) options.idle();
    Frame f;
    hal::can::ReceiveStatus rs;
    while ((rs = bus.Receive(&f)) == hal::can::ReceiveStatus::kFrame) {
      if (!client.OnFrame(f, NowUs(options)) && options.on_other_frame) options.on_other_frame(f);
      if (client.result() != SdoResult::kInProgress) break;
    }
    if (rs == hal::can::ReceiveStatus::kError) {
      client.Abort(kSdoAbortGeneral);
      throw SdoError(Where(op, node, client.index(), client.sub()) + ": the bus receive failed",
                     node, client.index(), client.sub(), 0, false);
    }
    const SdoResult r = client.Poll(NowUs(options));
    if (r == SdoResult::kDone) return;
    if (r == SdoResult::kTimedOut) {
      std::string msg = Where(op, node, client.index(), client.sub()) + ": no response within " +
                        std::to_string(options.timeout_ms) + " ms";
      if (client.send_failures() > 0) {
        msg += std::string(" (") + std::to_string(client.send_failures()) +
               " request frame(s) not sent: " + hal::can::ToString(client.last_send_status()) + ")";
      }
      throw SdoError(msg, node, client.index(), client.sub(), kSdoAbortTimeout, true);
    }
    if (r == SdoResult::kAborted) {
      char code[16];
      std::snprintf(code, sizeof(code), "0x%08X", static_cast<unsigned>(client.abort_code()));
      throw SdoError(Where(op, node, client.index(), client.sub()) +
                         (client.aborted_by_server() ? ": aborted by the node: "
                                                     : ": aborted by the client: ") +
                         code + " (" + SdoAbortText(client.abort_code()) + ")",
                     node, client.index(), client.sub(), client.abort_code(), false);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(options.poll_interval_us));
  }
}

void CheckNode(const char* op, NodeId node, std::uint16_t index, std::uint8_t sub) {
  if (!IsValidNodeId(node)) {
    throw std::invalid_argument(Where(op, node, index, sub) + ": node id not in 1..127");
  }
}

}  // namespace

void SdoWrite(hal::can::Bus& bus, NodeId node, std::uint16_t index, std::uint8_t sub,
              std::span<const std::uint8_t> bytes, const SdoOptions& options) {
  CheckNode("write", node, index, sub);
  if (bytes.size() > kSdoMaxBytes) {
    throw std::invalid_argument(Where("write", node, index, sub) + ": " +
                                std::to_string(bytes.size()) + " bytes, at most " +
                                std::to_string(kSdoMaxBytes));
  }
  SdoClient client(&bus, node);
  client.StartDownload(index, sub, bytes, NowUs(options), options.timeout_ms * 1000);
  RunTransfer(bus, client, "write", options);
}

std::vector<std::uint8_t> SdoRead(hal::can::Bus& bus, NodeId node, std::uint16_t index,
                                  std::uint8_t sub, const SdoOptions& options) {
  CheckNode("read", node, index, sub);
  SdoClient client(&bus, node);
  client.StartUpload(index, sub, NowUs(options), options.timeout_ms * 1000);
  RunTransfer(bus, client, "read", options);
  return {client.data().begin(), client.data().end()};
}

void SdoWriteString(hal::can::Bus& bus, NodeId node, std::uint16_t index, std::uint8_t sub,
                    const std::string& value, const SdoOptions& options) {
  SdoWrite(bus, node, index, sub,
           std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(value.data()),
                                         value.size()),
           options);
}

template <typename T>
void SdoWriteValue(hal::can::Bus& bus, NodeId node, std::uint16_t index, std::uint8_t sub, T value,
                   const SdoOptions& options) {
  std::uint8_t bytes[sizeof(T)];
  StoreLittleEndian(static_cast<std::uint64_t>(value), bytes, sizeof(T));
  SdoWrite(bus, node, index, sub, bytes, options);
}

template <typename T>
T SdoReadValue(hal::can::Bus& bus, NodeId node, std::uint16_t index, std::uint8_t sub,
               const SdoOptions& options) {
  const std::vector<std::uint8_t> bytes = SdoRead(bus, node, index, sub, options);
  if (bytes.size() != sizeof(T)) {
    throw SdoError(Where("read", node, index, sub) + ": expected " + std::to_string(sizeof(T)) +
                       " bytes, the node sent " + std::to_string(bytes.size()),
                   node, index, sub, 0, false);
  }
  return static_cast<T>(LoadLittleEndian(bytes.data(), sizeof(T)));
}

// The integer types of CiA 301's UNSIGNED8..INTEGER32.
#define WBCD_SDO_VALUE_TYPE(T)                                                           \
  template void SdoWriteValue<T>(hal::can::Bus&, NodeId, std::uint16_t, std::uint8_t, T, \
                                 const SdoOptions&);                                     \
  template T SdoReadValue<T>(hal::can::Bus&, NodeId, std::uint16_t, std::uint8_t,        \
                             const SdoOptions&);
WBCD_SDO_VALUE_TYPE(std::uint8_t)
WBCD_SDO_VALUE_TYPE(std::uint16_t)
WBCD_SDO_VALUE_TYPE(std::uint32_t)
WBCD_SDO_VALUE_TYPE(std::int8_t)
WBCD_SDO_VALUE_TYPE(std::int16_t)
WBCD_SDO_VALUE_TYPE(std::int32_t)
#undef WBCD_SDO_VALUE_TYPE

std::string SdoReadString(hal::can::Bus& bus, NodeId node, std::uint16_t index, std::uint8_t sub,
                          const SdoOptions& options) {
  const std::vector<std::uint8_t> bytes = SdoRead(bus, node, index, sub, options);
  return {bytes.begin(), bytes.end()};
}

void SdoWriteAll(hal::can::Bus& bus, NodeId node, std::span<const SdoWriteRequest> writes,
                 const SdoOptions& options) {
  for (const SdoWriteRequest& w : writes) {
    if (w.size != 1 && w.size != 2 && w.size != 4) {
      throw std::invalid_argument(Where("write", node, w.index, w.sub) + ": size " +
                                  std::to_string(w.size) + " is not 1, 2 or 4 bytes");
    }
    std::uint8_t bytes[4];
    StoreLittleEndian(w.value, bytes, w.size);
    SdoWrite(bus, node, w.index, w.sub, std::span<const std::uint8_t>(bytes, w.size), options);
  }
}

}  // namespace hal::canopen
