#pragma once
// SDO client (CiA 301 section 7.2.4): expedited and segmented download (write) and upload (read)
// of one object of one server node.
//
// Two layers:
//  * SdoClient: a non-blocking state machine for one transfer at a time. Start..., feed every
//    received frame to OnFrame, call Poll for the timeout. noexcept, no allocation (a fixed
//    buffer of kSdoMaxBytes), so a transfer may run beside the tick.
//  * SdoWrite / SdoRead and the typed helpers: blocking, for start-up only (never in the tick).
//    They poll the bus with a short sleep and throw SdoError on an abort or a timeout.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "hal/can/bus.h"
#include "hal/can/frame.h"
#include "hal/canopen/cob_id.h"
#include "hal/canopen/sdo.h"
#include "hal/clock.h"

namespace hal::canopen {

inline constexpr std::size_t kSdoMaxBytes = 1024;  ///< largest segmented transfer [bytes]

enum class SdoResult : std::uint8_t {
  kIdle = 0,    ///< no transfer started
  kInProgress,  ///< waiting for the server
  kDone,        ///< finished; for an upload data() holds the value
  kAborted,     ///< aborted by the server or by this client; see abort_code()
  kTimedOut,    ///< the server did not answer in time (an abort 0x05040000 was sent)
};

const char* ToString(SdoResult result) noexcept;

class SdoClient {
 public:
  /// A client of the SDO server of `server`, sending on `bus` (not owned, must outlive this).
  /// Throws std::invalid_argument on a bad node id or a null bus.
  SdoClient(hal::can::Bus* bus, NodeId server);

  /// Starts writing `data` (0..kSdoMaxBytes bytes; up to 4 expedited, else segmented) to
  /// index:sub. `timeout_us` is the longest wait for each server response [us]. False if a
  /// transfer is in progress or data is too long.
  bool StartDownload(std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> data,
                     std::int64_t now_us, std::int64_t timeout_us) noexcept;
  /// Starts reading index:sub.
  bool StartUpload(std::uint16_t index, std::uint8_t sub, std::int64_t now_us,
                   std::int64_t timeout_us) noexcept;

  /// Takes a received frame. Returns true if it was this transfer's SDO response (0x580 + node
  /// while a transfer is in progress), which it consumes; false: not ours, the caller keeps it.
  bool OnFrame(const hal::can::Frame& frame, std::int64_t now_us) noexcept;

  /// Checks the response timeout at `now_us` [us] and returns the transfer's result.
  SdoResult Poll(std::int64_t now_us) noexcept;

  /// Aborts the transfer in progress with `code` (an abort frame is sent).
  void Abort(std::uint32_t code) noexcept;

  SdoResult result() const noexcept { return result_; }
  /// The abort code of a kAborted (or kSdoAbortTimeout for kTimedOut) transfer; else 0.
  std::uint32_t abort_code() const noexcept { return abort_code_; }
  /// Whether the server sent the abort (else this client aborted: toggle, protocol, timeout).
  bool aborted_by_server() const noexcept { return aborted_by_server_; }
  /// The uploaded value of a finished upload.
  std::span<const std::uint8_t> data() const noexcept { return {buffer_.data(), size_}; }
  NodeId server() const noexcept { return server_; }
  std::uint16_t index() const noexcept { return index_; }
  std::uint8_t sub() const noexcept { return sub_; }
  /// Frames on 0x580 + node during a transfer that were not 8-byte SDO frames [-].
  std::int64_t malformed() const noexcept { return malformed_; }
  /// Request frames the bus did not take (dropped, down) [-]; such a transfer times out.
  std::int64_t send_failures() const noexcept { return send_failures_; }
  hal::can::SendStatus last_send_status() const noexcept { return last_send_status_; }

 private:
  enum class Phase : std::uint8_t {
    kNone,
    kDownloadInitiate,  ///< sent initiate download, waiting for its response
    kDownloadSegment,   ///< sent a download segment
    kUploadInitiate,
    kUploadSegment,
  };

  void Send(const hal::can::Frame& frame, std::int64_t now_us) noexcept;
  void SendDownloadSegment(std::int64_t now_us) noexcept;
  void SendUploadSegmentRequest(std::int64_t now_us) noexcept;
  void Finish(SdoResult result) noexcept;
  void ClientAbort(std::uint32_t code) noexcept;
  hal::can::Frame RequestFrame() const noexcept;

  hal::can::Bus* bus_;
  NodeId server_;
  Phase phase_ = Phase::kNone;
  SdoResult result_ = SdoResult::kIdle;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  std::uint32_t abort_code_ = 0;
  bool aborted_by_server_ = false;
  std::array<std::uint8_t, kSdoMaxBytes> buffer_{};
  std::size_t size_ = 0;      ///< download: bytes to send; upload: bytes received
  std::size_t offset_ = 0;    ///< download: bytes sent so far
  std::size_t expected_ = 0;  ///< upload: size indicated by the server (if indicated_)
  bool indicated_ = false;
  bool toggle_ = false;  ///< toggle bit of the segment in flight (starts at 0)
  bool last_segment_ = false;
  std::int64_t timeout_us_ = 0;
  std::int64_t deadline_us_ = 0;
  std::int64_t malformed_ = 0;
  std::int64_t send_failures_ = 0;
  hal::can::SendStatus last_send_status_ = hal::can::SendStatus::kOk;
};

/// A start-up SDO failure: the message names the node, index:sub and the abort text or the
/// timeout, e.g. "SDO write of node 5 object 0x1017:00 aborted by the node: 0x06010002 (attempt
/// to write a read only object)".
class SdoError : public std::runtime_error {
 public:
  SdoError(const std::string& what, NodeId node, std::uint16_t index, std::uint8_t sub,
           std::uint32_t abort_code, bool timed_out);
  NodeId node() const noexcept { return node_; }
  std::uint16_t index() const noexcept { return index_; }
  std::uint8_t sub() const noexcept { return sub_; }
  /// The abort code (0 when the failure was not an abort, e.g. a length mismatch of a typed
  /// read or a receive failure; kSdoAbortTimeout on a timeout).
  std::uint32_t abort_code() const noexcept { return abort_code_; }
  bool timed_out() const noexcept { return timed_out_; }

 private:
  NodeId node_;
  std::uint16_t index_;
  std::uint8_t sub_;
  std::uint32_t abort_code_;
  bool timed_out_;
};

struct SdoOptions {
  std::int64_t timeout_ms = 100;        ///< longest wait for each server response [ms]
  std::int64_t poll_interval_us = 200;  ///< sleep between bus polls [us]
  /// Receives every frame read while waiting that is not this transfer's response (boot-ups,
  /// EMCYs, heartbeats). Without it such frames are dropped, by the caller's choice.
  std::function<void(const hal::can::Frame&)> on_other_frame;
  /// Called on every poll before the sleep. An in-process rig (tests) runs its slaves here, as
  /// the memory bus is single-threaded.
  std::function<void()> idle;
  /// The timeouts' time; nullptr: CLOCK_MONOTONIC. Outlives the transfer.
  const hal::Clock* clock = nullptr;
};

/// Writes `bytes` to node:index:sub; blocks until the server confirms. Throws SdoError.
void SdoWrite(hal::can::Bus& bus, NodeId node, std::uint16_t index, std::uint8_t sub,
              std::span<const std::uint8_t> bytes, const SdoOptions& options = {});
/// Reads node:index:sub. Throws SdoError.
std::vector<std::uint8_t> SdoRead(hal::can::Bus& bus, NodeId node, std::uint16_t index,
                                  std::uint8_t sub, const SdoOptions& options = {});

/// Writes an integer object (UNSIGNED8..INTEGER32, `T` its C++ type: std::uint8_t ..
/// std::int32_t) as sizeof(T) little-endian bytes. Throws SdoError.
template <typename T>
void SdoWriteValue(hal::can::Bus& bus, NodeId node, std::uint16_t index, std::uint8_t sub, T value,
                   const SdoOptions& options = {});
void SdoWriteString(hal::can::Bus& bus, NodeId node, std::uint16_t index, std::uint8_t sub,
                    const std::string& value, const SdoOptions& options = {});

/// Reads an integer object: the server must send exactly sizeof(T) bytes, else SdoError (length
/// mismatch).
template <typename T>
T SdoReadValue(hal::can::Bus& bus, NodeId node, std::uint16_t index, std::uint8_t sub,
               const SdoOptions& options = {});
std::string SdoReadString(hal::can::Bus& bus, NodeId node, std::uint16_t index, std::uint8_t sub,
                          const SdoOptions& options = {});

/// One write of a configuration sequence: `size` (1, 2 or 4) low bytes of `value`.
struct SdoWriteRequest {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t value = 0;
  std::uint8_t size = 4;  ///< [bytes]
};

/// Runs `writes` in order; the first failure throws SdoError.
void SdoWriteAll(hal::can::Bus& bus, NodeId node, std::span<const SdoWriteRequest> writes,
                 const SdoOptions& options = {});

}  // namespace hal::canopen
