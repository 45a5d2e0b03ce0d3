#include "daemon/rt_setup.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>

namespace wbcd {
namespace {

// Deeper than any tick goes (the controller keeps its matrices in its workspace, not on the
// stack): 256 KiB of the default 8 MiB.
constexpr std::size_t kPrefaultStackBytes = 256 * 1024;

std::string Limit(int resource) {
  rlimit r{};
  if (getrlimit(resource, &r) != 0) return "?";
  return r.rlim_cur == RLIM_INFINITY ? "unlimited" : std::to_string(r.rlim_cur);
}

}  // namespace

std::string LockMemory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return "";
  const int err = errno;  // before anything else can overwrite it
  return std::string("mlockall: ") + std::strerror(err) + " (RLIMIT_MEMLOCK " +
         Limit(RLIMIT_MEMLOCK) + " bytes; the unit sets LimitMEMLOCK=infinity)";
}

void PrefaultStack() {
  volatile unsigned char stack[kPrefaultStackBytes];
  // One write per page is enough; volatile keeps the compiler from dropping the writes.
  for (std::size_t i = 0; i < sizeof(stack); i += 4096) stack[i] = 0;
}

std::string MakeThreadRealtime(int priority, int cpu) {
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (err != 0) {
      return "pinning the RT thread to CPU " + std::to_string(cpu) + ": " + std::strerror(err);
    }
  }
  sched_param param{};
  param.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (err != 0) {
    return "SCHED_FIFO priority " + std::to_string(priority) + ": " + std::strerror(err) +
           " (RLIMIT_RTPRIO " + Limit(RLIMIT_RTPRIO) + "; the unit sets LimitRTPRIO=90)";
  }
  return "";
}

}  // namespace wbcd
