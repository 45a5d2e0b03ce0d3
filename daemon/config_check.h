#pragma once
// wbcd --check (docs/deploy.md, "Checking a configuration"; docs/tools.md): loads and
// cross-checks everything the daemon would load at start-up, without starting anything: the
// configuration, the URDF against it, the CAN map with its bus-load budget at the control rate,
// the reference limits against the standing robot, the real-time CPU, and the world of
// --sim-world. wbcd.service runs it as ExecStartPre=, so a bad file stops the start with the
// file and line in the journal instead of a half-started daemon.

#include <cstdio>

#include "common/command_line.h"

namespace wbcd {

/// Checks what `options` names. Prints one summary line per item to `out` and every error
/// (FILE:LINE: what, as the loaders word them) to `err`; returns the number of errors. Items
/// that depend on a failed one (the model on the configuration) are skipped, not counted.
int CheckConfiguration(const cli::SharedOptions& options, std::FILE* out, std::FILE* err);

}  // namespace wbcd
