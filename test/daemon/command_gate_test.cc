// CommandGate: the E-stop passes whatever came before it, stale and replayed commands are
// refused, a poisoned session harms no other, the table stays bounded; and the hardened
// decoders (lcmtypes/harden_decoders.cmake) return -1 on the packets that used to throw.

#include "daemon/command_gate.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <wbcd/command_t.hpp>
#include <wbcd/hal_status_t.hpp>
#include <wbcd/wbc_status_t.hpp>

namespace wbcd {
namespace {

constexpr std::int64_t kMaxAgeUs = 1'000'000;
constexpr std::int64_t kNow = 5'000'000'000;  // a CLOCK_MONOTONIC time, 5000 s after boot

command_t Command(std::int8_t request, std::int64_t session, std::int64_t seq,
                  std::int64_t utime = kNow, const std::string& source = "wbcd-cmd") {
  command_t c;
  c.utime = utime;
  c.session = session;
  c.seq = seq;
  c.request = request;
  c.source = source;
  return c;
}

std::vector<std::uint8_t> Encode(const command_t& c) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(c.getEncodedSize()));
  c.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

// Byte offset of command_t's string-length field: fingerprint, utime, session, seq, request.
constexpr std::size_t kSourceLengthOffset = 8 + 8 + 8 + 8 + 1;

void PutBigEndian32(std::vector<std::uint8_t>* buf, std::size_t at, std::int32_t value) {
  const auto u = static_cast<std::uint32_t>(value);
  for (int k = 0; k < 4; ++k) (*buf)[at + k] = static_cast<std::uint8_t>(u >> (24 - 8 * k));
}

TEST(CommandGate, AcceptsAFreshCommandAndRefusesItsReplay) {
  CommandGate gate(kMaxAgeUs);
  EXPECT_EQ(gate.Check(Command(command_t::REQUEST_ENABLE, 7, 1), kNow), CommandVerdict::kAccepted);
  EXPECT_EQ(gate.Check(Command(command_t::REQUEST_ENABLE, 7, 1), kNow + 10),
            CommandVerdict::kReplay);
  EXPECT_EQ(gate.Check(Command(command_t::REQUEST_DAMP, 7, 2), kNow + 20),
            CommandVerdict::kAccepted);
  EXPECT_EQ(gate.counts().accepted, 2);
  EXPECT_EQ(gate.counts().rejected_replay, 1);
}

TEST(CommandGate, RefusesStaleAndFutureUtimesOverflowSafely) {
  CommandGate gate(kMaxAgeUs);
  for (const std::int64_t utime :
       {kNow - kMaxAgeUs - 1, kNow + kMaxAgeUs + 1, INT64_MIN, INT64_MAX, std::int64_t{0}}) {
    EXPECT_EQ(gate.Check(Command(command_t::REQUEST_ENABLE, 1, 1, utime), kNow),
              CommandVerdict::kStale)
        << utime;
  }
  EXPECT_EQ(gate.Check(Command(command_t::REQUEST_ENABLE, 1, 1, kNow - kMaxAgeUs), kNow),
            CommandVerdict::kAccepted);
  EXPECT_EQ(gate.counts().rejected_stale, 5);
}

TEST(CommandGate, TheEstopPassesWhateverItsUtimeSessionAndSeq) {
  CommandGate gate(kMaxAgeUs);
  // Someone spoofs the operator tool's name with the largest sequence number ...
  ASSERT_EQ(gate.Check(Command(command_t::REQUEST_DAMP, 42, INT64_MAX), kNow),
            CommandVerdict::kAccepted);
  // ... the E-stop still passes, from that session, any other, stale, replayed, any seq.
  EXPECT_EQ(gate.Check(Command(command_t::REQUEST_ESTOP, 42, 1), kNow), CommandVerdict::kAccepted);
  EXPECT_EQ(gate.Check(Command(command_t::REQUEST_ESTOP, 42, INT64_MIN, INT64_MIN), kNow),
            CommandVerdict::kAccepted);
  EXPECT_EQ(gate.Check(Command(command_t::REQUEST_ESTOP, 42, INT64_MIN, INT64_MIN), kNow),
            CommandVerdict::kAccepted);
  // And the next run of the real tool (a new session) is not a replay either.
  EXPECT_EQ(gate.Check(Command(command_t::REQUEST_RELEASE_ESTOP, 43, 1), kNow),
            CommandVerdict::kAccepted);
}

TEST(CommandGate, RefusesUnknownRequests) {
  CommandGate gate(kMaxAgeUs);
  EXPECT_EQ(gate.Check(Command(6, 1, 1), kNow), CommandVerdict::kRequest);
  EXPECT_EQ(gate.Check(Command(-1, 1, 2), kNow), CommandVerdict::kRequest);
  EXPECT_EQ(gate.counts().rejected_request, 2);
}

TEST(CommandGate, TheSessionTableStaysBoundedAndKeepsTheLiveSessions) {
  CommandGate gate(kMaxAgeUs);
  // 25 000 senders, each with its own name and session: the table holds at most kMaxSessions.
  for (int i = 0; i < 25'000; ++i) {
    EXPECT_EQ(
        gate.Check(Command(command_t::REQUEST_NONE, i, 1, kNow, "s" + std::to_string(i)), kNow + i),
        CommandVerdict::kAccepted);
  }
  EXPECT_LE(gate.sessions(), CommandGate::kMaxSessions);
  // A session still in the table refuses its replay.
  const int last = 25'000 - 1;
  EXPECT_EQ(gate.Check(Command(command_t::REQUEST_NONE, last, 1, kNow, "s" + std::to_string(last)),
                       kNow + last),
            CommandVerdict::kReplay);
}

TEST(CommandGate, ALongSourceIsCutAndPrintedSafely) {
  CommandGate gate(kMaxAgeUs);
  const std::string noisy = std::string("\x1b[2Joperator\n", 13) + std::string(10'000, 'x');
  EXPECT_EQ(gate.Check(Command(command_t::REQUEST_NONE, 1, 1, kNow, noisy), kNow),
            CommandVerdict::kAccepted);
  const std::string shown = Printable(noisy, CommandGate::kMaxSourceChars);
  EXPECT_EQ(shown.size(), CommandGate::kMaxSourceChars);
  EXPECT_EQ(shown.substr(0, 13), "?[2Joperator?");
}

// The packets that used to throw std::length_error out of the LCM callback (and end the daemon).
TEST(HardenedDecoders, AStringLengthOfZeroOrLessIsAMalformedMessage) {
  const std::vector<std::uint8_t> good = Encode(Command(command_t::REQUEST_ESTOP, 1, 1));
  for (const std::int32_t length : {0, -1, INT32_MIN, INT32_MAX}) {
    std::vector<std::uint8_t> bad = good;
    PutBigEndian32(&bad, kSourceLengthOffset, length);
    command_t out;
    int decoded = 0;
    EXPECT_NO_THROW(decoded = out.decode(bad.data(), 0, static_cast<int>(bad.size())));
    EXPECT_LT(decoded, 0) << length;
    CommandGate gate(kMaxAgeUs);
    EXPECT_EQ(gate.CheckEncoded(bad.data(), static_cast<int>(bad.size()), kNow, &out),
              CommandVerdict::kDecode);
  }
  // The 31-byte packet of the report: fingerprint + fields, the length field 0, nothing after.
  std::vector<std::uint8_t> short_packet(good.begin(), good.begin() + kSourceLengthOffset + 4);
  PutBigEndian32(&short_packet, kSourceLengthOffset, 0);
  command_t out;
  EXPECT_LT(out.decode(short_packet.data(), 0, static_cast<int>(short_packet.size())), 0);
}

TEST(HardenedDecoders, ACountBeyondTheMessageIsRefusedBeforeAnyAllocation) {
  hal_status_t h;
  h.num_devices = 0;
  h.num_buses = 0;
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(h.getEncodedSize()));
  h.encode(buf.data(), 0, static_cast<int>(buf.size()));
  // num_devices: after the fingerprint, utime, tick, backend, read and write failures.
  const std::size_t num_devices_at = 8 + 8 + 8 + 1 + 8 + 8;
  for (const std::int32_t n : {-1, INT32_MIN, INT32_MAX, 1'000'000}) {
    std::vector<std::uint8_t> bad = buf;
    PutBigEndian32(&bad, num_devices_at, n);
    hal_status_t out;
    int decoded = 0;
    EXPECT_NO_THROW(decoded = out.decode(bad.data(), 0, static_cast<int>(bad.size())));
    EXPECT_LT(decoded, 0) << n;
    EXPECT_LE(out.device_name.capacity(), 64U) << n;  // no allocation of the claimed size
  }
  wbc_status_t w;
  w.num_tasks = 0;
  std::vector<std::uint8_t> wb(static_cast<std::size_t>(w.getEncodedSize()));
  w.encode(wb.data(), 0, static_cast<int>(wb.size()));
  // reason_text's length: fingerprint, utime, tick, mode, previous_mode, reason,
  // transition_utime, transition_tick, transitions.
  const std::size_t reason_len_at = 8 + 8 + 8 + 1 + 1 + 2 + 8 + 8 + 4;
  PutBigEndian32(&wb, reason_len_at, 0);
  wbc_status_t out;
  int decoded = 0;
  EXPECT_NO_THROW(decoded = out.decode(wb.data(), 0, static_cast<int>(wb.size())));
  EXPECT_LT(decoded, 0);
}

}  // namespace
}  // namespace wbcd
