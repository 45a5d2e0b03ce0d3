#pragma once
// The command line of every wbcd executable (docs/tools.md, "The command-line convention"):
// one parser, one help format, one set of exit codes.
//
//   --help      the usage with every option described (units, defaults) on stdout, exit 0
//   --version   "PROGRAM VERSION (git COMMIT)" on stdout, exit 0
//   usage error one line on stderr, "PROGRAM: what is wrong (PROGRAM --help)", exit 2
//   runtime error (a bad file, an unusable device or network): one line on stderr, exit 1
//
// Options are `--name VALUE` or `--name=VALUE`; everything else is a positional argument, and
// `--` ends the options. A tool with commands (wbcd-model info, wbcd-qp solve, ...) describes
// them with a CommandSet, each command a CommandLine of its own.
//
// SharedOptions are the options that wbcd and wbcd-rig share (they load the same configuration
// and the same CAN map, and build the same world).

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace wbcd::cli {

/// Exit statuses of every tool (docs/tools.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntimeError = 1;
inline constexpr int kExitUsage = 2;

/// A command line that cannot be run: an unknown option, a missing or malformed value, a
/// missing argument. what() is the one line after "PROGRAM: ".
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

/// "0.1.0 (git 0123abcd4567)": the project's version and the commit the build tree was
/// configured from ("-dirty" when tracked files differed from it, "unknown" outside a clone).
std::string VersionText();

enum class Outcome {
  kRun,      ///< the options were parsed: run the program
  kHelp,     ///< --help was printed: exit 0
  kVersion,  ///< --version was printed: exit 0
};

class CommandLine {
 public:
  /// `program`: "wbcd", or "wbcd-model info" for a command; `synopsis`: the usage line after the
  /// program's name; `about`: one or more sentences on what the program does.
  CommandLine(std::string program, std::string synopsis, std::string about);

  // Options. `help` says what the option does, with its unit and its default; an option given
  // twice keeps its last value (lists keep all).
  void Flag(const std::string& name, bool* out, const std::string& help);
  void Text(const std::string& name, const std::string& metavar, std::string* out,
            const std::string& help);
  void List(const std::string& name, const std::string& metavar, std::vector<std::string>* out,
            const std::string& help);
  /// A finite number > `greater_than` (a usage error names the option and the value).
  void Number(const std::string& name, const std::string& metavar, double* out,
              const std::string& help, double greater_than = 0.0);

  /// Positional arguments in order; an optional one only after the required ones. `Rest` takes
  /// all that are left (at least one when `required`), each checked against `choices` when
  /// that is not empty.
  void Positional(const std::string& metavar, std::string* out, const std::string& help,
                  bool required = true);
  void Rest(const std::string& metavar, std::vector<std::string>* out, const std::string& help,
            bool required, std::vector<std::string> choices = {});

  /// Options that must be given (a usage error "--config is missing" otherwise).
  void Require(const std::string& name);

  /// A paragraph printed after the options (exit statuses, examples).
  void Epilog(const std::string& text);

  /// Parses argv[first..argc). --help and --version print to stdout. Throws UsageError.
  Outcome Parse(int argc, char** argv, int first = 1);
  Outcome Parse(const std::vector<std::string>& args);

  /// The --help text.
  std::string Help() const;
  const std::string& program() const { return program_; }
  const std::string& synopsis() const { return synopsis_; }
  const std::string& about() const { return about_; }

 private:
  enum class Kind { kFlag, kText, kList, kNumber };
  struct Option {
    std::string name;
    std::string metavar;
    std::string help;
    Kind kind;
    void* out;
    double greater_than;
    bool required;
    bool seen;
  };
  struct Arg {
    std::string metavar;
    std::string help;
    bool required;
    std::string* one;
    std::vector<std::string>* rest;
    std::vector<std::string> choices;
  };
  Option* Find(const std::string& name);
  void Add(Option option);
  void Store(Option* option, const std::string& value);

  std::string program_;
  std::string synopsis_;
  std::string about_;
  std::string epilog_;
  std::vector<Option> options_;
  std::vector<Arg> args_;
};

/// A tool whose first argument names a command (wbcd-model info|dynamics, wbcd-qp
/// solve|compare, wbcd-sim run, wbcd-cmd status).
class CommandSet {
 public:
  CommandSet(std::string program, std::string about);
  /// Adds a command "PROGRAM NAME"; the reference stays valid for the set's lifetime.
  CommandLine& Add(const std::string& name, const std::string& synopsis, const std::string& about);
  void Epilog(const std::string& text);
  /// Picks the command named by argv[1] and parses the rest with it; *chosen is its name.
  /// --help, -h and --version as argv[1] are the tool's. Throws UsageError.
  Outcome Parse(int argc, char** argv, std::string* chosen);
  std::string Help() const;

 private:
  std::string program_;
  std::string about_;
  std::string epilog_;
  std::vector<std::string> names_;
  std::vector<std::unique_ptr<CommandLine>> commands_;
};

/// Runs `body` as a tool's main: its return value is the exit status; a UsageError is one line
/// on stderr and exit 2, any other exception one line "PROGRAM: what" and exit 1.
int Main(const char* program, const std::function<int()>& body);

/// The options of wbcd and wbcd-rig that load the robot (configuration, CAN map, world).
struct SharedOptions {
  std::string config;                      ///< --config FILE: config/wbcd.yaml or a copy
  std::vector<std::string> overrides;      ///< --set key=value: keys of the configuration
  std::vector<std::string> can_overrides;  ///< --set-can key=value: keys of the CAN map
  std::string sim_world;    ///< --sim-world SCENARIO.yaml: its world ("" = flat ground)
  double duration_s = 0.0;  ///< --duration S of wall time [s]; 0: until a signal
};

/// Registers SharedOptions' options on `line` (--config required).
void AddSharedOptions(CommandLine* line, SharedOptions* out);

}  // namespace wbcd::cli
