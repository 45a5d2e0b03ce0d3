#include "hal/can/socketcan_bus.h"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace hal::can {

namespace {

[[noreturn]] void Fail(const std::string& interface, const char* what, int err) {
  std::string msg = "CAN interface " + interface + ": " + what + ": " + std::strerror(err);
  if (err == EAFNOSUPPORT) msg += " (this kernel has no SocketCAN; see docs/can.md)";
  if (err == ENODEV) msg += " (no such interface; docs/deploy.md shows how to bring it up)";
  throw CanOpenError(msg);
}

std::int64_t Us(const timespec& t) { return t.tv_sec * 1000000LL + t.tv_nsec / 1000; }

// CLOCK_REALTIME (the kernel's SO_TIMESTAMP clock) minus CLOCK_MONOTONIC, now [us].
std::int64_t RealtimeMinusMonotonicUs() noexcept {
  timespec rt{};
  timespec mono{};
  clock_gettime(CLOCK_REALTIME, &rt);
  clock_gettime(CLOCK_MONOTONIC, &mono);
  return Us(rt) - Us(mono);
}

// Exact-id receive filters, and the error frames the bus state needs.
void SetFilters(int fd, const SocketCanOptions& o) {
  std::vector<can_filter> filters;
  for (std::uint32_t id : o.accept_ids) {
    filters.push_back({id, CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_SFF_MASK});
  }
  if (!o.accept_ids.empty() &&
      setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                 static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
    Fail(o.interface, "setsockopt(CAN_RAW_FILTER)", errno);
  }
  if (o.receive_errors) {
    // Not CAN_ERR_BUSERROR: it may flood (one frame per bus error).
    const can_err_mask_t mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_TRX |
                                CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask)) != 0) {
      Fail(o.interface, "setsockopt(CAN_RAW_ERR_FILTER)", errno);
    }
  }
}

// FD frames, own frames, kernel receive stamps, the kernel's drop counter, the receive buffer.
void SetOptions(int fd, const SocketCanOptions& o) {
  const int on = 1;
  if (o.fd && setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) != 0) {
    Fail(o.interface, "setsockopt(CAN_RAW_FD_FRAMES)", errno);
  }
  if (o.receive_own && setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof(on)) != 0) {
    Fail(o.interface, "setsockopt(CAN_RAW_RECV_OWN_MSGS)", errno);
  }
  if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof(on)) != 0) {
    Fail(o.interface, "setsockopt(SO_TIMESTAMP)", errno);
  }
  if (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) != 0) {
    Fail(o.interface, "setsockopt(SO_RXQ_OVFL)", errno);
  }
  if (o.receive_buffer_bytes > 0 && setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &o.receive_buffer_bytes,
                                               sizeof(o.receive_buffer_bytes)) != 0) {
    Fail(o.interface, "setsockopt(SO_RCVBUF)", errno);
  }
}

// An FD bus needs the interface's MTU of 72 (CANFD_MTU): say how to set it.
void CheckFdMtu(int fd, const std::string& name) {
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, name.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFMTU, &ifr) != 0) Fail(name, "ioctl(SIOCGIFMTU)", errno);
  if (ifr.ifr_mtu != CANFD_MTU) {
    throw CanOpenError("CAN interface " + name + ": configured for CAN FD but its MTU is " +
                       std::to_string(ifr.ifr_mtu) + ", not " + std::to_string(CANFD_MTU) +
                       " (ip link set " + name + " mtu 72)");
  }
}

}  // namespace

SocketCanBus::SocketCanBus(SocketCanOptions options) : options_(std::move(options)) {
  const std::string& name = options_.interface;
  if (name.empty() || name.size() >= IFNAMSIZ) {
    throw CanOpenError("CAN interface \"" + name + "\": not a valid interface name");
  }
  // fd_ closes the socket if a later step throws (a member constructed before the throw is
  // destroyed with it).
  fd_ = UniqueFd(socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
  if (!fd_.valid()) Fail(name, "socket(PF_CAN, SOCK_RAW, CAN_RAW)", errno);
  const unsigned index = if_nametoindex(name.c_str());
  if (index == 0) Fail(name, "if_nametoindex", errno);
  // Filters before bind, so no unfiltered frame is queued in between.
  SetFilters(fd_.get(), options_);
  SetOptions(fd_.get(), options_);
  if (options_.fd) CheckFdMtu(fd_.get(), name);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (bind(fd_.get(), reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    Fail(name, "bind", errno);
  }
}

SocketCanBus::~SocketCanBus() = default;

SendStatus SocketCanBus::Send(const Frame& frame) noexcept {
  if (frame.error || !IsValidLength(frame.len, frame.fd) || (frame.fd && !options_.fd) ||
      (frame.fd && frame.rtr) || frame.id > (frame.extended ? kExtendedIdMask : kStandardIdMask)) {
    return SendStatus::kInvalid;
  }
  canfd_frame out{};
  out.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0U) | (frame.rtr ? CAN_RTR_FLAG : 0U);
  out.len = frame.len;
  if (frame.fd && frame.brs) out.flags = CANFD_BRS;
  std::memcpy(out.data, frame.data.data(), frame.len);
  const std::size_t size = frame.fd ? CANFD_MTU : CAN_MTU;
  const ssize_t n = write(fd_.get(), &out, size);
  if (n == static_cast<ssize_t>(size)) {
    ++counters_.tx_frames;
    return SendStatus::kOk;
  }
  if (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) {
    ++counters_.tx_dropped;
    return SendStatus::kDropped;
  }
  if (n < 0 && (errno == ENETDOWN || errno == ENODEV || errno == ENXIO)) return SendStatus::kDown;
  return SendStatus::kError;
}

SendStatus SocketCanBus::InjectErrorFrame(const Frame& error_frame) noexcept {
  can_frame out{};
  out.can_id = CAN_ERR_FLAG | (error_frame.id & CAN_ERR_MASK);
  out.len = CAN_ERR_DLC;
  std::memcpy(out.data, error_frame.data.data(), CAN_ERR_DLC);
  const ssize_t n = write(fd_.get(), &out, CAN_MTU);
  if (n == static_cast<ssize_t>(CAN_MTU)) return SendStatus::kOk;
  return (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) ? SendStatus::kDropped
                                                          : SendStatus::kError;
}

ReceiveStatus SocketCanBus::Receive(Frame* frame) noexcept {
  for (;;) {
    canfd_frame in{};
    iovec iov{&in, sizeof(in)};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control_;
    msg.msg_controllen = sizeof(control_);
    const ssize_t n = recvmsg(fd_.get(), &msg, MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return ReceiveStatus::kEmpty;
      if (errno == EINTR) continue;
      return ReceiveStatus::kError;
    }
    std::int64_t stamp_us = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMP) {
        timeval tv{};
        std::memcpy(&tv, CMSG_DATA(c), sizeof(tv));
        stamp_us = tv.tv_sec * 1000000LL + tv.tv_usec - RealtimeMinusMonotonicUs();
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
        counters_.rx_overflow += static_cast<std::uint32_t>(drops - kernel_drops_);
        kernel_drops_ = drops;
      }
    }
    const bool fd_frame = n == static_cast<ssize_t>(CANFD_MTU);
    if ((n != static_cast<ssize_t>(CAN_MTU) && !fd_frame) ||
        in.len > (fd_frame ? CANFD_MAX_DLEN : CAN_MAX_DLEN)) {
      ++counters_.rx_malformed;
      continue;
    }
    Frame& f = *frame;
    f.error = (in.can_id & CAN_ERR_FLAG) != 0;
    f.extended = (in.can_id & CAN_EFF_FLAG) != 0;
    f.rtr = (in.can_id & CAN_RTR_FLAG) != 0;
    f.id = f.error ? (in.can_id & CAN_ERR_MASK)
                   : (in.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK));
    f.fd = fd_frame;
    f.brs = fd_frame && (in.flags & CANFD_BRS) != 0;
    f.len = in.len;
    std::memcpy(f.data.data(), in.data, in.len);
    f.stamp_us = stamp_us;
    if (f.error) {
      ++counters_.error_frames;
    } else {
      ++counters_.rx_frames;
    }
    return ReceiveStatus::kFrame;
  }
}

}  // namespace hal::can
