#pragma once
// rig::SdoServer: the SDO server of one emulated node (CiA 301 section 7.2.4): expedited and
// segmented download and upload on an ObjectDictionary. Aborts: object does not exist,
// sub-index does not exist, read-only / write-only, length mismatch, toggle bit, command
// specifier, and whatever a write hook returns. Block transfer is not supported (aborted with
// "command specifier").

#include <cstdint>
#include <optional>
#include <vector>

#include "hal/can/frame.h"
#include "hal/canopen/cob_id.h"
#include "sim_backend/rig/object_dictionary.h"

namespace rig {

struct SdoServerCounters {
  std::int64_t requests = 0;     ///< well-formed requests handled [-]
  std::int64_t aborts_sent = 0;  ///< abort frames sent [-]
  std::int64_t aborts_received = 0;
  std::int64_t malformed = 0;  ///< request frames that were not 8-byte data frames [-]
};

class SdoServer {
 public:
  static constexpr std::size_t kMaxBytes = 1024;  ///< largest segmented download [bytes]

  /// Serves `od` (not owned) as node `node`.
  SdoServer(hal::canopen::NodeId node, ObjectDictionary* od);

  /// Handles a request on 0x600 + node; returns the response (or abort) to send on 0x580 + node,
  /// none for a client abort or a malformed frame.
  std::optional<hal::can::Frame> Handle(const hal::can::Frame& request);
  /// Drops a transfer in progress (NMT reset).
  void Reset();

  const SdoServerCounters& counters() const { return counters_; }
  /// The last abort code this server sent (0 if none).
  std::uint32_t last_abort_code() const { return last_abort_code_; }

 private:
  enum class Phase : std::uint8_t { kIdle, kDownload, kUpload };

  hal::can::Frame Response(std::uint8_t b0) const;
  hal::can::Frame Abort(std::uint32_t code);
  hal::can::Frame InitiateDownload(const hal::can::Frame& request);
  hal::can::Frame DownloadSegment(const hal::can::Frame& request);
  hal::can::Frame InitiateUpload();
  hal::can::Frame UploadSegment(const hal::can::Frame& request);

  hal::canopen::NodeId node_;
  ObjectDictionary* od_;
  Phase phase_ = Phase::kIdle;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  bool toggle_ = false;  ///< toggle bit expected in the next segment
  bool size_indicated_ = false;
  std::size_t expected_ = 0;          ///< download: indicated size [bytes]
  std::vector<std::uint8_t> buffer_;  ///< download: received; upload: the value to send
  std::size_t offset_ = 0;            ///< upload: bytes sent so far
  SdoServerCounters counters_;
  std::uint32_t last_abort_code_ = 0;
};

}  // namespace rig
