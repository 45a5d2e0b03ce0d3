#include "sim_backend/rig/sdo_server.h"

#include <algorithm>

#include "hal/canopen/little_endian.h"
#include "hal/canopen/sdo.h"

namespace rig {

namespace hc = hal::canopen;
using hal::can::Frame;

SdoServer::SdoServer(hc::NodeId node, ObjectDictionary* od) : node_(node), od_(od) {}

void SdoServer::Reset() {
  phase_ = Phase::kIdle;
  buffer_.clear();
  offset_ = 0;
}

Frame SdoServer::Response(std::uint8_t b0) const {
  Frame f;
  f.id = hc::SdoResponseCobId(node_);
  f.len = hc::kSdoLength;
  f.data[0] = b0;
  hc::StoreLittleEndian(index_, &f.data[1], 2);
  f.data[3] = sub_;
  return f;
}

Frame SdoServer::Abort(std::uint32_t code) {
  ++counters_.aborts_sent;
  last_abort_code_ = code;
  Reset();
  return hc::MakeSdoAbort(hc::SdoResponseCobId(node_), index_, sub_, code);
}

std::optional<Frame> SdoServer::Handle(const Frame& request) {
  if (request.rtr || request.extended || request.len != hc::kSdoLength) {
    ++counters_.malformed;
    return std::nullopt;
  }
  ++counters_.requests;
  const std::uint8_t ccs = request.data[0] >> 5;
  const bool initiate = ccs == hc::kSdoCcsInitiateDownload || ccs == hc::kSdoCcsInitiateUpload;
  if (initiate || ccs == hc::kSdoCsAbort) {
    // An initiate (or an abort) carries the multiplexer; a new initiate ends any transfer.
    index_ = static_cast<std::uint16_t>(hc::LoadLittleEndian(&request.data[1], 2));
    sub_ = request.data[3];
  }
  switch (ccs) {
    case hc::kSdoCcsInitiateDownload:
      return InitiateDownload(request);
    case hc::kSdoCcsDownloadSegment:
      return DownloadSegment(request);
    case hc::kSdoCcsInitiateUpload:
      return InitiateUpload();
    case hc::kSdoCcsUploadSegment:
      return UploadSegment(request);
    case hc::kSdoCsAbort:
      ++counters_.aborts_received;
      Reset();
      return std::nullopt;
    default:
      return Abort(hc::kSdoAbortCommandSpecifier);  // block transfer (5, 6) and 7
  }
}

Frame SdoServer::InitiateDownload(const Frame& request) {
  Reset();
  const std::uint8_t b0 = request.data[0];
  const bool expedited = (b0 & 0x02) != 0;
  const bool indicated = (b0 & 0x01) != 0;
  if (std::uint32_t code = od_->CheckWritable(index_, sub_)) return Abort(code);
  const int object_size = od_->size_bytes(index_, sub_);
  if (expedited) {
    // Without the size the data is the object's size (4 bytes for a string).
    std::size_t n = indicated ? 4 - ((b0 >> 2) & 0x03) : (object_size ? object_size : 4);
    if (n > 4) n = 4;
    const std::span<const std::uint8_t> data(request.data.data() + 4, n);
    if (std::uint32_t code = od_->SdoWrite(index_, sub_, data)) return Abort(code);
    return Response(hc::kSdoScsInitiateDownload << 5);
  }
  size_indicated_ = indicated;
  expected_ = indicated ? hc::LoadLittleEndian(&request.data[4], 4) : 0;
  if (indicated && object_size != 0 && expected_ != static_cast<std::size_t>(object_size)) {
    return Abort(hc::kSdoAbortLengthMismatch);
  }
  if (expected_ > kMaxBytes) return Abort(hc::kSdoAbortOutOfMemory);
  phase_ = Phase::kDownload;
  toggle_ = false;
  return Response(hc::kSdoScsInitiateDownload << 5);
}

Frame SdoServer::DownloadSegment(const Frame& request) {
  if (phase_ != Phase::kDownload) return Abort(hc::kSdoAbortCommandSpecifier);
  const std::uint8_t b0 = request.data[0];
  const bool t = (b0 & 0x10) != 0;
  if (t != toggle_) return Abort(hc::kSdoAbortToggleBit);
  const std::size_t n = hc::kSdoSegmentMax - ((b0 >> 1) & 0x07);
  const bool last = (b0 & 0x01) != 0;
  if (buffer_.size() + n > kMaxBytes) return Abort(hc::kSdoAbortOutOfMemory);
  buffer_.insert(buffer_.end(), request.data.begin() + 1, request.data.begin() + 1 + n);
  const std::uint8_t ack =
      static_cast<std::uint8_t>((hc::kSdoScsDownloadSegment << 5) | (toggle_ ? 0x10 : 0));
  toggle_ = !toggle_;
  if (!last) return Response(ack);
  if (size_indicated_ && buffer_.size() != expected_) return Abort(hc::kSdoAbortLengthMismatch);
  const std::vector<std::uint8_t> value = std::move(buffer_);
  Reset();
  if (std::uint32_t code = od_->SdoWrite(index_, sub_, value)) return Abort(code);
  return Response(ack);
}

Frame SdoServer::InitiateUpload() {
  Reset();
  std::vector<std::uint8_t> value;
  if (std::uint32_t code = od_->SdoRead(index_, sub_, &value)) return Abort(code);
  if (!value.empty() && value.size() <= 4) {
    // Expedited, size indicated: n = 4 - size bytes without data.
    Frame f = Response(static_cast<std::uint8_t>((hc::kSdoScsInitiateUpload << 5) |
                                                 ((4 - value.size()) << 2) | 0x03));
    std::copy(value.begin(), value.end(), f.data.begin() + 4);
    return f;
  }
  Frame f = Response((hc::kSdoScsInitiateUpload << 5) | 0x01);
  hc::StoreLittleEndian(value.size(), &f.data[4], 4);
  buffer_ = std::move(value);
  offset_ = 0;
  toggle_ = false;
  phase_ = Phase::kUpload;
  return f;
}

Frame SdoServer::UploadSegment(const Frame& request) {
  if (phase_ != Phase::kUpload) return Abort(hc::kSdoAbortCommandSpecifier);
  const bool t = (request.data[0] & 0x10) != 0;
  if (t != toggle_) return Abort(hc::kSdoAbortToggleBit);
  const std::size_t n = std::min<std::size_t>(buffer_.size() - offset_, hc::kSdoSegmentMax);
  const bool last = offset_ + n == buffer_.size();
  Frame f;
  f.id = hc::SdoResponseCobId(node_);
  f.len = hc::kSdoLength;
  f.data[0] = static_cast<std::uint8_t>((hc::kSdoScsUploadSegment << 5) | (toggle_ ? 0x10 : 0) |
                                        ((hc::kSdoSegmentMax - n) << 1) | (last ? 1 : 0));
  std::copy_n(buffer_.begin() + offset_, n, f.data.begin() + 1);
  offset_ += n;
  toggle_ = !toggle_;
  if (last) Reset();
  return f;
}

}  // namespace rig
