#pragma once
// Fault injection for wbcd-rig (docs/can.md, "The rig"): a script of timed commands, from a file
// (--faults FILE) or one per line on stdin (without "at", applied at once).
//
//   at 2.0 fault lf_wheel 0x2310   # the drive goes FAULT with that error code (and sends EMCY)
//   at 2.0 emcy arm_2 0x4310       # an EMCY, the node carries on
//   at 3.0 silence lf_haa          # the node stops sending anything (heartbeat, PDOs, SDO)
//   at 4.0 resume lf_haa           # ... and sends again (with a boot-up)
//   at 3.0 stick lf_kfe            # its position / velocity stop updating (stuck sensor)
//   at 3.5 unstick lf_kfe
//   at 5.0 flood leg_lf 0.5        # 0.5 s of back-to-back frames of id 0x001 on the bus
//   at 6.0 bus-off leg_rh          # the bus goes bus-off: error frame, the nodes on it go quiet
//   at 7.0 restart leg_rh          # the controller restarts: error frame, the nodes boot up
//   at 8.0 report                 # log the base position and every node's state
//   at 8.5 reset-world            # the robot standing at the start again (between tests)
//   at 9.0 quit
//
// Times are the rig's simulated time [s]: SYNCs received times the control period, so a script
// means the same at any pace the VM holds. '#' starts a comment.

#include <cstdint>
#include <string>
#include <vector>

namespace rig {

enum class FaultAction : std::uint8_t {
  kDriveFault,
  kEmcy,
  kSilence,
  kResume,
  kStick,
  kUnstick,
  kFlood,
  kBusOff,
  kRestart,
  kReport,
  kResetWorld,
  kQuit,
};

const char* ToString(FaultAction action) noexcept;

struct FaultCommand {
  double at_s = 0.0;  ///< simulated time [s]; 0 for a command from stdin (at once)
  FaultAction action = FaultAction::kQuit;
  std::string target;       ///< node (device) or bus name; empty for quit
  std::uint16_t code = 0;   ///< error code (fault, emcy)
  double duration_s = 0.0;  ///< flood
  std::string where;        ///< "file:line", for messages
};

/// One command. `timed`: the line starts with "at SECONDS". Throws std::runtime_error naming
/// `where` and what is wrong.
FaultCommand ParseFaultCommand(const std::string& line, bool timed, const std::string& where);

/// A whole script (comments and blank lines skipped), sorted by time. Throws like the above.
std::vector<FaultCommand> ParseFaultScript(const std::string& text, const std::string& source);

}  // namespace rig
