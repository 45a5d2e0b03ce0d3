#pragma once
// LcmUdpReceiver: the daemon's own receive side of LCM's udpm transport, in place of
// liblcm's (docs/daemon.md, "Commands and the threat model").
//
// Why not liblcm's: LCM 1.3.1 (Debian 12) reassembles fragmented messages in its receive thread
// without checking a fragment's header against the datagram's length: two crafted datagrams
// (the first fragment of a message that never completes, then a fragment header cut to 18
// bytes) make it memcpy about 4 GB and end the process (adversarial_lcm_e2e_test,
// BrokenLcmFraming). It also queues at most 30 messages per subscription, so a burst of junk
// on the command channel pushed real commands (an E-stop among them) out of the queue. This
// receiver reads the socket itself, on the bridge's thread:
//   - only LCM's short-message format (magic "LC02", sequence number, channel name with its
//     NUL, payload) is taken: every message the daemon subscribes to (command_t, reference_t)
//     fits one datagram, so a fragment ("LC03") is counted and dropped, never reassembled;
//   - every length is checked against the datagram before it is read;
//   - all waiting datagrams are read per call (bounded), with a large socket receive buffer,
//     so the bridge keeps up with a flood instead of dropping at liblcm's queue.
// Publishing stays with liblcm (its send path is not affected). For other URLs (memq:// in
// tests) Open() returns nullptr and the bridge subscribes through liblcm as before.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace wbcd {

struct LcmUdpCounters {
  std::int64_t datagrams = 0;       ///< read from the socket
  std::int64_t delivered = 0;       ///< to a subscribed channel's handler
  std::int64_t fragments = 0;       ///< "LC03" fragments dropped
  std::int64_t malformed = 0;       ///< too short, no channel terminator, unknown magic
  std::int64_t other_channels = 0;  ///< well-formed, for a channel nobody here reads
};

class LcmUdpReceiver {
 public:
  using Handler = std::function<void(const void* data, std::uint32_t size)>;

  /// For a "udpm://GROUP:PORT?..." URL: a socket bound to PORT, joined to GROUP, non-blocking,
  /// with a receive buffer of `recv_buf_size` (from the URL, default 4 MiB; the kernel caps it
  /// at net.core.rmem_max, docs/deploy.md). nullptr for any other provider. Throws
  /// std::runtime_error naming the URL if the socket cannot be set up.
  static std::unique_ptr<LcmUdpReceiver> Open(const std::string& url);
  ~LcmUdpReceiver();
  LcmUdpReceiver(const LcmUdpReceiver&) = delete;
  LcmUdpReceiver& operator=(const LcmUdpReceiver&) = delete;

  void Subscribe(const std::string& channel, Handler handler);
  int fd() const noexcept { return fd_; }
  /// Reads and dispatches the datagrams waiting, at most `max`; returns how many were read.
  int Drain(int max);
  const LcmUdpCounters& counters() const noexcept { return counters_; }

  /// Parses one datagram: the channel and payload of a well-formed short message, or why not.
  /// (Public for the tests and the fuzzer.)
  enum class Parse : std::uint8_t { kMessage, kFragment, kMalformed };
  static Parse ParseDatagram(const std::uint8_t* data, std::size_t size, std::string* channel,
                             const std::uint8_t** payload, std::size_t* payload_size);

 private:
  explicit LcmUdpReceiver(int fd) : fd_(fd) {}
  void Dispatch(const std::uint8_t* data, std::size_t size);

  int fd_ = -1;
  struct Subscription {
    std::string channel;
    Handler handler;
  };
  std::vector<Subscription> subscriptions_;
  std::vector<std::uint8_t> buffer_;
  std::string channel_;
  LcmUdpCounters counters_;
};

}  // namespace wbcd
