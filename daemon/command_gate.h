#pragma once
// CommandGate: the daemon's gate for command_t (docs/daemon.md, "Commands and the threat
// model"). Runs on the LCM thread. LCM is unauthenticated and host-local: anyone on the robot
// PC can publish anything, so the gate cannot tell a spoofed sender from a real one. What it does
// guarantee is that no message can disable a later one:
//   - ESTOP is accepted from any decodable message, whatever its utime, session and seq, and
//     touches no state: nothing sent before can make a later E-stop a "replay";
//   - every other request must be fresh: utime within max_age_us of the receive time
//     (CLOCK_MONOTONIC of the same PC), which refuses a replayed log and a sender on another
//     clock, and bounds what a replayed message can do to that window;
//   - within the window, replays are refused per (source, session): seq must grow within a
//     session. A session is a random number the sender draws per run, so a message with
//     seq = INT64_MAX poisons only its own session, never the next run of the same tool;
//   - the session table is bounded (kMaxSessions entries, memory fixed at construction's
//     order): an entry older than the freshness window is reused first (a replay of it would be
//     stale anyway), then the least recently used one.
// What decides whether a request is applied is the state machine (debounce, modes): the gate
// only filters the transport.
// Not thread-safe: one LCM thread owns it.

#include <array>
#include <cstdint>
#include <string>

#include <wbcd/command_t.hpp>

namespace wbcd {

enum class CommandVerdict : std::uint8_t { kAccepted, kDecode, kRequest, kStale, kReplay };

const char* ToString(CommandVerdict verdict) noexcept;

struct CommandCounts {
  std::int64_t accepted = 0;
  std::int64_t rejected_decode = 0;
  std::int64_t rejected_request = 0;
  std::int64_t rejected_stale = 0;
  std::int64_t rejected_replay = 0;
  std::int64_t rejected() const noexcept {
    return rejected_decode + rejected_request + rejected_stale + rejected_replay;
  }
};

class CommandGate {
 public:
  /// Senders whose replay state is kept at once [-].
  static constexpr std::size_t kMaxSessions = 32;
  /// Longest source name kept and printed [characters]; longer ones are cut.
  static constexpr std::size_t kMaxSourceChars = 32;

  /// \param max_age_us  largest |utime - receive time| of a non-E-stop command
  ///                    (safety.command_max_age_s) [us]
  explicit CommandGate(std::int64_t max_age_us);

  /// Decodes `size` bytes into `*out` (never throws) and checks it; counts the verdict.
  CommandVerdict CheckEncoded(const void* data, int size, std::int64_t now_us, command_t* out);
  /// Checks a decoded command received at `now_us` (CLOCK_MONOTONIC) and counts the verdict.
  CommandVerdict Check(const command_t& cmd, std::int64_t now_us);

  const CommandCounts& counts() const noexcept { return counts_; }
  /// Sessions in the table now [-].
  std::size_t sessions() const noexcept;

 private:
  struct Session {
    bool used = false;
    std::string source;  // cut to kMaxSourceChars
    std::int64_t session = 0;
    std::int64_t last_seq = 0;
    std::int64_t last_us = 0;  // receive time of its latest accepted command [us]
  };
  CommandVerdict Classify(const command_t& cmd, std::int64_t now_us);
  Session* Find(const std::string& source, std::int64_t session);
  Session* Slot(std::int64_t now_us);

  std::int64_t max_age_us_;
  std::array<Session, kMaxSessions> table_{};
  CommandCounts counts_;
};

/// `text` cut to `max_chars`, with every byte outside printable ASCII shown as '?': a name
/// from the wire is never printed raw into the journal or a terminal.
std::string Printable(const std::string& text, std::size_t max_chars);

}  // namespace wbcd
