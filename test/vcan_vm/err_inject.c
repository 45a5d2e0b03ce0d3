// err_inject: injects SocketCAN error frames from user space on a (v)can interface, and checks
// how the kernel delivers them. Built by test/vcan_vm/run-in-vm (--cbin) with the host's gcc and
// run in the QEMU guest or on a host that has vcan.
//
//   err_inject check IFACE
//       Opens three CAN_RAW sockets on IFACE: E (CAN_RAW_ERR_FILTER = CAN_ERR_MASK), P (defaults:
//       no error frames) and S (sender). S sends an error frame (can_id CAN_ERR_FLAG |
//       CAN_ERR_BUSOFF, len CAN_ERR_DLC) and then a data frame 0x123. Passes (exit 0) when E
//       receives the error frame and P's first frame is the data frame (so P never saw the error
//       frame); prints what each socket received. Exit 1 on a delivery miss, 2 on a setup error.
//   err_inject send IFACE [CLASS_HEX [D0 .. D7 hex]]
//       Sends one error frame: can_id CAN_ERR_FLAG | CLASS (default 0x40, CAN_ERR_BUSOFF),
//       len 8, the given data bytes (default zeros). This is how a rig emulates bus-off on vcan.
#include <errno.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

static int open_bound(const char *iface, const char *what) {
  int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) {
    fprintf(stderr, "err_inject: socket(PF_CAN) for %s: %s\n", what, strerror(errno));
    return -1;
  }
  unsigned int ifindex = if_nametoindex(iface);
  if (ifindex == 0) {
    fprintf(stderr, "err_inject: no interface %s: %s\n", iface, strerror(errno));
    close(s);
    return -1;
  }
  struct sockaddr_can addr;
  memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = (int)ifindex;
  if (bind(s, (struct sockaddr *)&addr, sizeof addr) < 0) {
    fprintf(stderr, "err_inject: bind %s to %s: %s\n", what, iface, strerror(errno));
    close(s);
    return -1;
  }
  return s;
}

static int last_msg_flags;  // recvmsg flags of the last frame read_frame returned

// Reads one frame within timeout_ms. Returns 1 and fills *f, 0 on timeout, -1 on error.
static int read_frame(int s, int timeout_ms, struct can_frame *f) {
  struct pollfd p = {.fd = s, .events = POLLIN};
  int n = poll(&p, 1, timeout_ms);
  if (n < 0) {
    fprintf(stderr, "err_inject: poll: %s\n", strerror(errno));
    return -1;
  }
  if (n == 0) return 0;
  struct iovec iov = {.iov_base = f, .iov_len = sizeof *f};
  struct msghdr msg;
  memset(&msg, 0, sizeof msg);
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  ssize_t r = recvmsg(s, &msg, 0);
  last_msg_flags = msg.msg_flags;
  if (r != (ssize_t)sizeof *f) {
    fprintf(stderr, "err_inject: read returned %zd: %s\n", r, strerror(errno));
    return -1;
  }
  return 1;
}

static void print_frame(const char *who, const struct can_frame *f) {
  printf("err_inject: %s received can_id=0x%08X len=%u data=", who, f->can_id, f->len);
  for (int i = 0; i < f->len && i < 8; ++i) printf("%02X", f->data[i]);
  printf("%s%s\n", (f->can_id & CAN_ERR_FLAG) ? " (error frame)" : "",
         (last_msg_flags & MSG_DONTROUTE) ? " [MSG_DONTROUTE: generated locally]" : "");
}

static int send_error_frame(int s, canid_t err_class, const unsigned char data[8]) {
  struct can_frame f;
  memset(&f, 0, sizeof f);
  f.can_id = CAN_ERR_FLAG | (err_class & CAN_ERR_MASK);
  f.len = CAN_ERR_DLC;
  memcpy(f.data, data, 8);
  ssize_t w = write(s, &f, sizeof f);
  if (w != (ssize_t)sizeof f) {
    fprintf(stderr, "err_inject: write of error frame 0x%08X refused by the kernel: %s\n",
            f.can_id, w < 0 ? strerror(errno) : "short write");
    return -1;
  }
  return 0;
}

static int cmd_check(const char *iface) {
  int e = open_bound(iface, "socket E (error filter)");
  int p = open_bound(iface, "socket P (plain)");
  int s = open_bound(iface, "socket S (sender)");
  if (e < 0 || p < 0 || s < 0) return 2;
  can_err_mask_t mask = CAN_ERR_MASK;
  if (setsockopt(e, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask) < 0) {
    fprintf(stderr, "err_inject: setsockopt(CAN_RAW_ERR_FILTER): %s\n", strerror(errno));
    return 2;
  }
  const unsigned char zeros[8] = {0};
  if (send_error_frame(s, CAN_ERR_BUSOFF, zeros) < 0) return 1;
  struct can_frame data;
  memset(&data, 0, sizeof data);
  data.can_id = 0x123;
  data.len = 2;
  data.data[0] = 0xAB;
  data.data[1] = 0xCD;
  if (write(s, &data, sizeof data) != (ssize_t)sizeof data) {
    fprintf(stderr, "err_inject: write of data frame 0x123: %s\n", strerror(errno));
    return 2;
  }
  printf("err_inject: sent error frame 0x%08X then data frame 0x123 on %s\n",
         CAN_ERR_FLAG | CAN_ERR_BUSOFF, iface);

  int ok = 1;
  struct can_frame f;
  int r = read_frame(e, 2000, &f);
  if (r < 0) return 2;
  if (r == 0) {
    printf("err_inject: FAIL: socket E (CAN_RAW_ERR_FILTER) received nothing\n");
    ok = 0;
  } else {
    print_frame("socket E (CAN_RAW_ERR_FILTER)", &f);
    if (f.can_id != (CAN_ERR_FLAG | CAN_ERR_BUSOFF) || f.len != CAN_ERR_DLC) {
      printf("err_inject: FAIL: socket E's first frame is not the bus-off error frame\n");
      ok = 0;
    }
  }
  r = read_frame(p, 2000, &f);
  if (r < 0) return 2;
  if (r == 0) {
    printf("err_inject: FAIL: socket P (no error filter) received nothing, not even 0x123\n");
    ok = 0;
  } else {
    print_frame("socket P (no error filter)", &f);
    if (f.can_id & CAN_ERR_FLAG) {
      printf("err_inject: FAIL: socket P received an error frame without CAN_RAW_ERR_FILTER\n");
      ok = 0;
    } else if (f.can_id != 0x123) {
      printf("err_inject: FAIL: socket P's first frame is not 0x123\n");
      ok = 0;
    }
  }
  close(e);
  close(p);
  close(s);
  printf("err_inject: %s\n", ok ? "PASS: error frame delivered only to the socket with "
                                  "CAN_RAW_ERR_FILTER"
                                : "FAIL");
  return ok ? 0 : 1;
}

static int cmd_send(int argc, char **argv) {
  const char *iface = argv[2];
  canid_t err_class = CAN_ERR_BUSOFF;
  unsigned char data[8] = {0};
  if (argc > 3) err_class = (canid_t)strtoul(argv[3], NULL, 16);
  for (int i = 4; i < argc && i < 12; ++i) data[i - 4] = (unsigned char)strtoul(argv[i], NULL, 16);
  int s = open_bound(iface, "sender");
  if (s < 0) return 2;
  if (send_error_frame(s, err_class, data) < 0) return 1;
  close(s);
  return 0;
}

int main(int argc, char **argv) {
  if (argc >= 3 && strcmp(argv[1], "check") == 0) return cmd_check(argv[2]);
  if (argc >= 3 && strcmp(argv[1], "send") == 0) return cmd_send(argc, argv);
  fprintf(stderr,
          "usage: err_inject check IFACE\n"
          "       err_inject send IFACE [CLASS_HEX [D0 .. D7]]   (default class 0x40 bus-off)\n");
  return 2;
}
