#pragma once
// SIGTERM and SIGINT as a flag that a process's main loop polls: the stop of wbcd-planner,
// wbcd-status and wbcd-rig (docs/tools.md: each exits 0 after either). The daemon waits for its
// signals with sigwait instead (daemon/wbcd_main.cc), so it does not use this.

#include <atomic>
#include <csignal>

namespace wbcd {

// Constant-initialized and lock-free: the one thing a signal handler may touch.
inline std::atomic<bool> g_stop_requested{false};

/// From now on SIGTERM and SIGINT set the flag that StopRequested() reads.
inline void InstallStopSignals() {
  struct sigaction sa {};
  sa.sa_handler = [](int) { g_stop_requested.store(true); };
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

/// True once SIGTERM or SIGINT arrived after InstallStopSignals().
inline bool StopRequested() { return g_stop_requested.load(); }

}  // namespace wbcd
