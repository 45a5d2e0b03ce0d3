#include "daemon/lcm_udp_receiver.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace wbcd {
namespace {

constexpr std::uint32_t kMagicShort = 0x4c433032;     // "LC02"
constexpr std::uint32_t kMagicFragment = 0x4c433033;  // "LC03"
constexpr std::size_t kHeaderBytes = 8;               // magic, sequence number
constexpr std::size_t kMaxChannelChars = 63;          // LCM's limit on channel names
constexpr std::size_t kMaxDatagram = 65536;
constexpr int kDefaultRecvBufBytes = 4 << 20;

std::uint32_t BigEndian32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

// "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=N" -> group, port, buffer size. False if the
// URL is not udpm.
bool ParseUdpmUrl(const std::string& url, std::string* group, int* port, int* recv_buf) {
  const std::string prefix = "udpm://";
  if (url.compare(0, prefix.size(), prefix) != 0) return false;
  const std::string rest = url.substr(prefix.size());
  const std::size_t q = rest.find('?');
  const std::string address = rest.substr(0, q);
  const std::size_t colon = address.rfind(':');
  *group = colon == std::string::npos ? address : address.substr(0, colon);
  *port = colon == std::string::npos ? 7667 : std::stoi(address.substr(colon + 1));
  *recv_buf = kDefaultRecvBufBytes;
  if (q != std::string::npos) {
    const std::string options = "&" + rest.substr(q + 1);
    const std::string key = "&recv_buf_size=";
    const std::size_t k = options.find(key);
    if (k != std::string::npos) *recv_buf = std::stoi(options.substr(k + key.size()));
  }
  if (group->empty()) *group = "239.255.76.67";
  return true;
}

}  // namespace

std::unique_ptr<LcmUdpReceiver> LcmUdpReceiver::Open(const std::string& url) {
  std::string group;
  int port = 0;
  int recv_buf = 0;
  try {
    if (!ParseUdpmUrl(url, &group, &port, &recv_buf)) return nullptr;
  } catch (const std::exception&) {
    throw std::runtime_error("LCM URL " + url + ": cannot read its port or recv_buf_size");
  }
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error("LCM URL " + url + ": socket: " + std::strerror(errno));
  std::unique_ptr<LcmUdpReceiver> r(new LcmUdpReceiver(fd));  // closes fd on any throw below
  auto fail = [&url](const char* what) {
    throw std::runtime_error("LCM URL " + url + ": " + what + ": " + std::strerror(errno));
  };
  const int one = 1;
  // Every LCM process on the host binds the same port (liblcm does the same).
  if (setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one)) != 0) fail("SO_REUSEADDR");
  // Capped by net.core.rmem_max; a smaller buffer still works, it only drops sooner.
  setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &recv_buf, sizeof(recv_buf));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_ANY);
  if (bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) fail("bind");
  ip_mreq mreq{};
  if (inet_pton(AF_INET, group.c_str(), &mreq.imr_multiaddr) != 1) {
    throw std::runtime_error("LCM URL " + url + ": '" + group + "' is not an IPv4 group");
  }
  mreq.imr_interface.s_addr = htonl(INADDR_ANY);
  if (setsockopt(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof(mreq)) != 0) {
    fail("IP_ADD_MEMBERSHIP (no multicast route? scripts/lcm-netns, docs/deploy.md)");
  }
  r->buffer_.resize(kMaxDatagram);
  r->channel_.reserve(kMaxChannelChars);
  return r;
}

LcmUdpReceiver::~LcmUdpReceiver() {
  if (fd_ >= 0) close(fd_);
}

void LcmUdpReceiver::Subscribe(const std::string& channel, Handler handler) {
  subscriptions_.push_back({channel, std::move(handler)});
}

LcmUdpReceiver::Parse LcmUdpReceiver::ParseDatagram(const std::uint8_t* data, std::size_t size,
                                                    std::string* channel,
                                                    const std::uint8_t** payload,
                                                    std::size_t* payload_size) {
  if (size < kHeaderBytes) return Parse::kMalformed;
  const std::uint32_t magic = BigEndian32(data);
  if (magic == kMagicFragment) return Parse::kFragment;
  if (magic != kMagicShort) return Parse::kMalformed;
  // The channel: at most kMaxChannelChars characters and its NUL, inside the datagram.
  const std::uint8_t* name = data + kHeaderBytes;
  const std::size_t left = size - kHeaderBytes;
  const std::size_t limit = left < kMaxChannelChars + 1 ? left : kMaxChannelChars + 1;
  const void* nul = std::memchr(name, 0, limit);
  if (nul == nullptr) return Parse::kMalformed;
  const std::size_t length = static_cast<std::size_t>(static_cast<const std::uint8_t*>(nul) - name);
  channel->assign(reinterpret_cast<const char*>(name), length);
  *payload = name + length + 1;
  *payload_size = left - length - 1;
  return Parse::kMessage;
}

void LcmUdpReceiver::Dispatch(const std::uint8_t* data, std::size_t size) {
  const std::uint8_t* payload = nullptr;
  std::size_t payload_size = 0;
  switch (ParseDatagram(data, size, &channel_, &payload, &payload_size)) {
    case Parse::kFragment:
      ++counters_.fragments;
      return;
    case Parse::kMalformed:
      ++counters_.malformed;
      return;
    case Parse::kMessage:
      break;
  }
  for (const Subscription& s : subscriptions_) {
    if (s.channel == channel_) {
      ++counters_.delivered;
      s.handler(payload, static_cast<std::uint32_t>(payload_size));
      return;
    }
  }
  ++counters_.other_channels;
}

int LcmUdpReceiver::Drain(int max) {
  int n = 0;
  while (n < max) {
    const ssize_t got = recv(fd_, buffer_.data(), buffer_.size(), 0);
    if (got < 0) break;  // EAGAIN: nothing more now (any other error: the next poll says)
    ++n;
    ++counters_.datagrams;
    Dispatch(buffer_.data(), static_cast<std::size_t>(got));
  }
  return n;
}

}  // namespace wbcd
