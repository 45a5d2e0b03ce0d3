#pragma once
// Real-time set-up of the process and of the RT thread (docs/daemon.md, "Threads"). Each
// call returns an empty string on success and otherwise what failed and why, with the limit to
// raise; the caller decides whether that is an error (config realtime.enabled) or a warning.

#include <string>

namespace wbcd {

/// mlockall(MCL_CURRENT | MCL_FUTURE): no page fault of the daemon's memory ever goes to disk.
/// Needs RLIMIT_MEMLOCK (LimitMEMLOCK=infinity in the unit) or CAP_IPC_LOCK.
std::string LockMemory();

/// Touches 256 KiB of the calling thread's stack, so that its pages are mapped (and, after
/// LockMemory, locked) before the loop: no page fault on the first deep call of a tick.
void PrefaultStack();

/// Pins the calling thread to `cpu` (-1: no pin) and gives it SCHED_FIFO at `priority`.
/// Needs RLIMIT_RTPRIO >= priority (LimitRTPRIO= in the unit) or CAP_SYS_NICE.
std::string MakeThreadRealtime(int priority, int cpu);

}  // namespace wbcd
