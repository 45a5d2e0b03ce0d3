// LcmUdpReceiver::ParseDatagram: LCM's short-message format is taken only when every length
// fits the datagram; fragments and anything else are refused without reading past the end (the
// datagrams that crash liblcm 1.3.1's own receiver among them).

#include "daemon/lcm_udp_receiver.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace wbcd {
namespace {

using Bytes = std::vector<std::uint8_t>;
using Parse = LcmUdpReceiver::Parse;

Bytes Header(std::uint32_t magic, std::uint32_t seq) {
  Bytes b;
  for (int k = 3; k >= 0; --k) b.push_back(static_cast<std::uint8_t>(magic >> (8 * k)));
  for (int k = 3; k >= 0; --k) b.push_back(static_cast<std::uint8_t>(seq >> (8 * k)));
  return b;
}

Bytes ShortMessage(const std::string& channel, const Bytes& payload) {
  Bytes b = Header(0x4c433032, 7);
  b.insert(b.end(), channel.begin(), channel.end());
  b.push_back(0);
  b.insert(b.end(), payload.begin(), payload.end());
  return b;
}

Parse ParseOf(const Bytes& b, std::string* channel = nullptr, std::size_t* size = nullptr) {
  std::string c;
  const std::uint8_t* payload = nullptr;
  std::size_t n = 0;
  const Parse p = LcmUdpReceiver::ParseDatagram(b.data(), b.size(), &c, &payload, &n);
  if (channel != nullptr) *channel = c;
  if (size != nullptr) *size = n;
  if (p == Parse::kMessage) {
    EXPECT_GE(payload, b.data());
    EXPECT_LE(payload + n, b.data() + b.size());  // never past the datagram
  }
  return p;
}

TEST(LcmUdpReceiver, TakesAShortMessage) {
  std::string channel;
  std::size_t size = 0;
  EXPECT_EQ(ParseOf(ShortMessage("WBCD_COMMAND", Bytes(31, 0x55)), &channel, &size),
            Parse::kMessage);
  EXPECT_EQ(channel, "WBCD_COMMAND");
  EXPECT_EQ(size, 31u);
  EXPECT_EQ(ParseOf(ShortMessage("X", {}), &channel, &size), Parse::kMessage);  // empty payload
  EXPECT_EQ(size, 0u);
}

TEST(LcmUdpReceiver, RefusesFragmentsCutHeadersAndUnterminatedChannels) {
  // The two datagrams of the liblcm crash: a fragment, and a fragment header cut to 18 bytes.
  Bytes fragment = Header(0x4c433033, 1000);
  fragment.resize(120, 0x41);
  EXPECT_EQ(ParseOf(fragment), Parse::kFragment);
  Bytes cut = Header(0x4c433033, 1001);
  cut.resize(18, 0);
  EXPECT_EQ(ParseOf(cut), Parse::kFragment);
  // Too short for the header, unknown magic, a channel without its NUL, a channel too long.
  for (std::size_t n = 0; n < 8; ++n) EXPECT_EQ(ParseOf(Bytes(n, 0x4c)), Parse::kMalformed) << n;
  EXPECT_EQ(ParseOf(Header(0x12345678, 1)), Parse::kMalformed);
  Bytes unterminated = Header(0x4c433032, 1);
  const std::string name = "WBCD_COMMAND";
  unterminated.insert(unterminated.end(), name.begin(), name.end());
  EXPECT_EQ(ParseOf(unterminated), Parse::kMalformed);
  EXPECT_EQ(ParseOf(ShortMessage(std::string(64, 'c'), Bytes(4, 0))), Parse::kMalformed);
  EXPECT_EQ(ParseOf(ShortMessage(std::string(63, 'c'), Bytes(4, 0))), Parse::kMessage);
}

TEST(LcmUdpReceiver, OnlyUdpmUrlsGetAReceiver) {
  EXPECT_EQ(LcmUdpReceiver::Open("memq://"), nullptr);
  EXPECT_EQ(LcmUdpReceiver::Open("file:///tmp/x.lcmlog"), nullptr);
  EXPECT_THROW(LcmUdpReceiver::Open("udpm://239.255.76.67:notaport"), std::runtime_error);
}

}  // namespace
}  // namespace wbcd
