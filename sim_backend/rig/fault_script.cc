#include "sim_backend/rig/fault_script.h"

#include <algorithm>
#include <map>
#include <sstream>
#include <stdexcept>

namespace rig {

const char* ToString(FaultAction action) noexcept {
  switch (action) {
    case FaultAction::kDriveFault:
      return "fault";
    case FaultAction::kEmcy:
      return "emcy";
    case FaultAction::kSilence:
      return "silence";
    case FaultAction::kResume:
      return "resume";
    case FaultAction::kStick:
      return "stick";
    case FaultAction::kUnstick:
      return "unstick";
    case FaultAction::kFlood:
      return "flood";
    case FaultAction::kBusOff:
      return "bus-off";
    case FaultAction::kRestart:
      return "restart";
    case FaultAction::kReport:
      return "report";
    case FaultAction::kResetWorld:
      return "reset-world";
    case FaultAction::kQuit:
      return "quit";
  }
  return "?";
}

namespace {

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw std::runtime_error(where + ": " + what);
}

double Number(const std::string& word, const std::string& where, const char* what) {
  try {
    std::size_t used = 0;
    const double v = std::stod(word, &used);
    if (used == word.size() && v >= 0.0) return v;
  } catch (const std::exception&) {
  }
  Fail(where, std::string(what) + " '" + word + "' is not a number >= 0");
}

std::uint16_t Code(const std::string& word, const std::string& where) {
  try {
    std::size_t used = 0;
    const unsigned long v = std::stoul(word, &used, 0);
    if (used == word.size() && v <= 0xFFFF) return static_cast<std::uint16_t>(v);
  } catch (const std::exception&) {
  }
  Fail(where, "error code '" + word + "' is not a 16-bit number (e.g. 0x2310)");
}

}  // namespace

FaultCommand ParseFaultCommand(const std::string& line, bool timed, const std::string& where) {
  static const std::map<std::string, FaultAction> kActions = {
      {"fault", FaultAction::kDriveFault},
      {"emcy", FaultAction::kEmcy},
      {"silence", FaultAction::kSilence},
      {"resume", FaultAction::kResume},
      {"stick", FaultAction::kStick},
      {"unstick", FaultAction::kUnstick},
      {"flood", FaultAction::kFlood},
      {"bus-off", FaultAction::kBusOff},
      {"restart", FaultAction::kRestart},
      {"report", FaultAction::kReport},
      {"reset-world", FaultAction::kResetWorld},
      {"quit", FaultAction::kQuit}};
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  FaultCommand cmd;
  cmd.where = where;
  std::size_t k = 0;
  if (timed) {
    if (words.size() < 2 || words[0] != "at") Fail(where, "expected \"at SECONDS COMMAND ...\"");
    cmd.at_s = Number(words[1], where, "time");
    k = 2;
  }
  if (k >= words.size()) Fail(where, "no command");
  const auto it = kActions.find(words[k]);
  if (it == kActions.end()) {
    Fail(where, "unknown command '" + words[k] +
                    "' (fault, emcy, silence, resume, stick, unstick, flood, bus-off, restart, "
                    "report, reset-world, quit)");
  }
  cmd.action = it->second;
  const std::vector<std::string> args(words.begin() + static_cast<long>(k) + 1, words.end());
  const bool needs_code =
      cmd.action == FaultAction::kDriveFault || cmd.action == FaultAction::kEmcy;
  const bool bare = cmd.action == FaultAction::kQuit || cmd.action == FaultAction::kReport ||
                    cmd.action == FaultAction::kResetWorld;
  const std::size_t expected = bare ? 0 : needs_code || cmd.action == FaultAction::kFlood ? 2 : 1;
  if (args.size() != expected) {
    Fail(where, std::string(ToString(cmd.action)) + " takes " + std::to_string(expected) +
                    " argument(s), got " + std::to_string(args.size()));
  }
  if (expected >= 1) cmd.target = args[0];
  if (needs_code) cmd.code = Code(args[1], where);
  if (cmd.action == FaultAction::kFlood) cmd.duration_s = Number(args[1], where, "duration");
  return cmd;
}

std::vector<FaultCommand> ParseFaultScript(const std::string& text, const std::string& source) {
  std::vector<FaultCommand> out;
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    out.push_back(ParseFaultCommand(line, true, source + ":" + std::to_string(n)));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const FaultCommand& a, const FaultCommand& b) { return a.at_s < b.at_s; });
  return out;
}

}  // namespace rig
