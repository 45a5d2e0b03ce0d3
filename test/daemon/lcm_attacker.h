#pragma once
// A hostile process on the robot PC's loopback, for test/daemon/adversarial_lcm_test.cc: raw
// LCM message bodies built by hand (a valid encode() with bytes patched, truncated, random) and
// published with the C API's lcm_publish(), which sends whatever bytes it is given; and raw UDP
// datagrams to LCM's multicast group for LCM's own framing (the "LC02"/"LC03" headers).
// Only ever used inside a private network namespace (scripts/lcm-netns): every address here is
// the namespace's loopback multicast group of config/wbcd.yaml.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace wbcd::test {

using Bytes = std::vector<std::uint8_t>;

// Byte offsets in the wire format (big-endian, 8-byte fingerprint first) of the lcmtypes/*.lcm
// fields the attacks patch.
// command_t: fingerprint(8) utime(8) session(8) seq(8) request(1) source(int32 length
// counting the NUL, then the characters and the NUL).
constexpr std::size_t kCommandUtimeOffset = 8;
constexpr std::size_t kCommandSessionOffset = 16;
constexpr std::size_t kCommandSeqOffset = 24;
constexpr std::size_t kCommandRequestOffset = 32;
constexpr std::size_t kCommandStringLengthOffset = 33;
// reference_t: fingerprint(8) utime(8) seq(8) validity_us(4) p_WG(3 doubles) ...
constexpr std::size_t kReferenceUtimeOffset = 8;
constexpr std::size_t kReferenceSeqOffset = 16;
constexpr std::size_t kReferenceValidityOffset = 24;

template <class T>
Bytes Encode(const T& msg) {
  Bytes b(static_cast<std::size_t>(msg.getEncodedSize()));
  const int n = msg.encode(b.data(), 0, static_cast<int>(b.size()));
  b.resize(n < 0 ? 0 : static_cast<std::size_t>(n));
  return b;
}

inline void PatchBe32(Bytes* b, std::size_t offset, std::int32_t value) {
  const auto u = static_cast<std::uint32_t>(value);
  for (int k = 0; k < 4; ++k) {
    (*b)[offset + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(u >> (24 - 8 * k));
  }
}

inline void PatchBe64(Bytes* b, std::size_t offset, std::int64_t value) {
  const auto u = static_cast<std::uint64_t>(value);
  for (int k = 0; k < 8; ++k) {
    (*b)[offset + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(u >> (56 - 8 * k));
  }
}

inline Bytes RandomBytes(std::mt19937_64* rng, std::size_t n) {
  Bytes b(n);
  for (std::uint8_t& x : b) x = static_cast<std::uint8_t>((*rng)() & 0xffu);
  return b;
}

// What a receiver's decode() makes of `bytes` as a T: true if it decodes (the generated decoder
// is the daemon's; a throw counts as "does not decode", as lcmtypes/decode.h does).
template <class T>
bool Decodes(const Bytes& bytes) {
  T out;
  try {
    return out.decode(bytes.data(), 0, static_cast<int>(bytes.size())) >= 0;
  } catch (...) {
    return false;
  }
}

// An lcm_t of its own for the attacker: it only publishes, so it never subscribes and LCM never
// starts a receive thread for it (nothing of the flood comes back into this object).
class RawLcm {
 public:
  explicit RawLcm(const char* url) : lcm_(lcm_create(url)) {}
  ~RawLcm() {
    if (lcm_ != nullptr) lcm_destroy(lcm_);
  }
  RawLcm(const RawLcm&) = delete;
  RawLcm& operator=(const RawLcm&) = delete;
  bool good() const { return lcm_ != nullptr; }
  // 0 on success, as lcm_publish().
  int Publish(const std::string& channel, const Bytes& bytes) {
    return lcm_publish(lcm_, channel.c_str(),
                       bytes.empty() ? static_cast<const void*>("") : bytes.data(),
                       static_cast<unsigned int>(bytes.size()));
  }

 private:
  lcm_t* lcm_;
};

// A plain UDP socket sending datagrams to LCM's multicast group and port (the udpm URL's), with
// TTL 0 and loopback on, like LCM's own sender: for headers that lcm_publish() would never write.
class UdpmDatagrams {
 public:
  UdpmDatagrams(const char* group, std::uint16_t port) : fd_(socket(AF_INET, SOCK_DGRAM, 0)) {
    addr_.sin_family = AF_INET;
    addr_.sin_port = htons(port);
    inet_pton(AF_INET, group, &addr_.sin_addr);
    if (fd_ < 0) return;
    const unsigned char ttl = 0, loop = 1;
    setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof(ttl));
    setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof(loop));
  }
  ~UdpmDatagrams() {
    if (fd_ >= 0) close(fd_);
  }
  UdpmDatagrams(const UdpmDatagrams&) = delete;
  UdpmDatagrams& operator=(const UdpmDatagrams&) = delete;
  bool good() const { return fd_ >= 0; }
  bool Send(const Bytes& datagram) {
    return sendto(fd_, datagram.data(), datagram.size(), 0,
                  reinterpret_cast<const sockaddr*>(&addr_),
                  sizeof(addr_)) == static_cast<ssize_t>(datagram.size());
  }

 private:
  int fd_;
  sockaddr_in addr_{};
};

// LCM 1.3.1's udpm framing (lcm_udpm.c): a short message is "LC02", a 32-bit sequence number,
// the NUL-terminated channel, the body; a fragment is "LC03", sequence number, the whole
// message's size, this fragment's offset (32 bits each), fragment number and fragment count
// (16 bits each), then (fragment 0 only) the channel and the data.
constexpr std::uint32_t kLcmMagicShort = 0x4c433032;
constexpr std::uint32_t kLcmMagicLong = 0x4c433033;

inline void AppendBe32(Bytes* b, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b->push_back(static_cast<std::uint8_t>(v >> (24 - 8 * k)));
}

inline void AppendBe16(Bytes* b, std::uint16_t v) {
  b->push_back(static_cast<std::uint8_t>(v >> 8));
  b->push_back(static_cast<std::uint8_t>(v & 0xffu));
}

inline Bytes ShortDatagram(std::uint32_t magic, std::uint32_t seqno, const std::string& channel,
                           bool terminate_channel, const Bytes& body) {
  Bytes d;
  AppendBe32(&d, magic);
  AppendBe32(&d, seqno);
  d.insert(d.end(), channel.begin(), channel.end());
  if (terminate_channel) d.push_back(0);
  d.insert(d.end(), body.begin(), body.end());
  return d;
}

inline Bytes FragmentDatagram(std::uint32_t seqno, std::uint32_t msg_size,
                              std::uint32_t fragment_offset, std::uint16_t fragment_no,
                              std::uint16_t fragments, const std::string& channel,
                              const Bytes& data) {
  Bytes d;
  AppendBe32(&d, kLcmMagicLong);
  AppendBe32(&d, seqno);
  AppendBe32(&d, msg_size);
  AppendBe32(&d, fragment_offset);
  AppendBe16(&d, fragment_no);
  AppendBe16(&d, fragments);
  if (fragment_no == 0) {
    d.insert(d.end(), channel.begin(), channel.end());
    d.push_back(0);
  }
  d.insert(d.end(), data.begin(), data.end());
  return d;
}

}  // namespace wbcd::test
