// BM_CanBackendCycle: the CAN backend's share of a control tick at 1 kHz (Read: drain 8 buses,
// decode 24 nodes' TPDOs, heartbeats and the state in model order; Write: 22 drive state
// machines, torque scaling, 22 RPDOs, 8 SYNCs, heartbeats) against wbcd-rig's nodes over the
// in-memory buses (tools/rig/in_memory_rig.h), on its manual clock. The rig answers between
// iterations, outside the timing. The SocketCAN system calls are not in it (no CAN on the benchmark
// machine): docs/benchmarks.md.

#include <benchmark/benchmark.h>

#include <string>

#include "tools/rig/in_memory_rig.h"

namespace {

void BM_CanBackendCycle(benchmark::State& bench) {
  rig::InMemoryCanRig f(std::string(WBCD_SOURCE_DIR) + "/config/", {}, {});
  f.backend_->Configure();
  f.backend_->Activate();
  for (int k = 0; k < 50; ++k) f.Cycle(true);  // every drive enabled
  int faults = 0;
  for (auto _ : bench) {
    f.backend_->Read(f.NowUs(), &f.state_);
    f.backend_->Write(f.NowUs(), f.command_);
    bench.PauseTiming();
    f.rig_->Poll(f.NowUs());
    f.AdvancePeriod();
    if (f.backend_->fault().kind != hal::FaultKind::kNone) ++faults;
    bench.ResumeTiming();
  }
  bench.counters["faults"] = faults;
}
BENCHMARK(BM_CanBackendCycle)->Unit(benchmark::kMicrosecond)->Iterations(5000);

}  // namespace
