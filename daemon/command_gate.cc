#include "daemon/command_gate.h"

#include "lcmtypes/decode.h"

namespace wbcd {

const char* ToString(CommandVerdict verdict) noexcept {
  switch (verdict) {
    case CommandVerdict::kAccepted:
      return "accepted";
    case CommandVerdict::kDecode:
      return "decode";
    case CommandVerdict::kRequest:
      return "unknown request";
    case CommandVerdict::kStale:
      return "stale utime";
    case CommandVerdict::kReplay:
      return "replay";
  }
  return "?";
}

std::string Printable(const std::string& text, std::size_t max_chars) {
  std::string out = text.substr(0, max_chars);
  for (char& c : out) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  return out;
}

CommandGate::CommandGate(std::int64_t max_age_us) : max_age_us_(max_age_us) {
  for (Session& s : table_) s.source.reserve(kMaxSourceChars);
}

CommandVerdict CommandGate::CheckEncoded(const void* data, int size, std::int64_t now_us,
                                         command_t* out) {
  // The generated decoder checks the fingerprint and every length (lcmtypes/
  // harden_decoders.cmake adds the string and count checks LCM leaves out); DecodeLcm catches
  // what the allocation of the source string may still throw.
  const bool decoded = size > 0 && DecodeLcm(data, static_cast<std::uint32_t>(size), out);
  if (!decoded) {
    ++counts_.rejected_decode;
    return CommandVerdict::kDecode;
  }
  return Check(*out, now_us);
}

CommandVerdict CommandGate::Check(const command_t& cmd, std::int64_t now_us) {
  const CommandVerdict verdict = Classify(cmd, now_us);
  switch (verdict) {
    case CommandVerdict::kAccepted:
      ++counts_.accepted;
      break;
    case CommandVerdict::kDecode:
      ++counts_.rejected_decode;
      break;
    case CommandVerdict::kRequest:
      ++counts_.rejected_request;
      break;
    case CommandVerdict::kStale:
      ++counts_.rejected_stale;
      break;
    case CommandVerdict::kReplay:
      ++counts_.rejected_replay;
      break;
  }
  return verdict;
}

CommandVerdict CommandGate::Classify(const command_t& cmd, std::int64_t now_us) {
  if (cmd.request < command_t::REQUEST_NONE || cmd.request > command_t::REQUEST_RELEASE_ESTOP) {
    return CommandVerdict::kRequest;
  }
  // The E-stop needs nothing but a decodable message: no state to poison, no clock to trust.
  if (cmd.request == command_t::REQUEST_ESTOP) return CommandVerdict::kAccepted;
  // now_us is a CLOCK_MONOTONIC time (well below 2^62) and max_age_us at most a minute: the
  // bounds cannot overflow, and utime is only compared, never subtracted.
  if (cmd.utime < now_us - max_age_us_ || cmd.utime > now_us + max_age_us_) {
    return CommandVerdict::kStale;
  }
  const std::string source = cmd.source.substr(0, kMaxSourceChars);
  Session* s = Find(source, cmd.session);
  if (s != nullptr) {
    if (cmd.seq <= s->last_seq) return CommandVerdict::kReplay;
  } else {
    s = Slot(now_us);
    s->used = true;
    s->source = source;
    s->session = cmd.session;
  }
  s->last_seq = cmd.seq;
  s->last_us = now_us;
  return CommandVerdict::kAccepted;
}

CommandGate::Session* CommandGate::Find(const std::string& source, std::int64_t session) {
  for (Session& s : table_) {
    if (s.used && s.session == session && s.source == source) return &s;
  }
  return nullptr;
}

CommandGate::Session* CommandGate::Slot(std::int64_t now_us) {
  Session* oldest = &table_[0];
  for (Session& s : table_) {
    // Free, or outside the freshness window: any replay of it is refused as stale.
    if (!s.used || s.last_us < now_us - max_age_us_) return &s;
    if (s.last_us < oldest->last_us) oldest = &s;
  }
  return oldest;
}

std::size_t CommandGate::sessions() const noexcept {
  std::size_t n = 0;
  for (const Session& s : table_) n += s.used ? 1 : 0;
  return n;
}

}  // namespace wbcd
