// The shared command-line parser and help format (common/command_line.h).
#include "common/command_line.h"

#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

namespace wbcd::cli {
namespace {

std::string UsageErrorOf(CommandLine* line, const std::vector<std::string>& args) {
  try {
    line->Parse(args);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(CommandLine, TakesTheSharedOptionsAndTheProgramsOwn) {
  SharedOptions o;
  bool own = false;
  CommandLine line("test", "--config FILE", "A test.");
  AddSharedOptions(&line, &o);
  line.Flag("--own", &own, "an option of the program's own");
  EXPECT_EQ(line.Parse({"--set", "a=1", "--config", "c.yaml", "--own", "--set-can", "b=2", "--set",
                        "c=3", "--sim-world=door.yaml", "--duration", "2.5"}),
            Outcome::kRun);
  EXPECT_EQ(o.config, "c.yaml");
  EXPECT_EQ(o.overrides, (std::vector<std::string>{"a=1", "c=3"}));
  EXPECT_EQ(o.can_overrides, (std::vector<std::string>{"b=2"}));
  EXPECT_EQ(o.sim_world, "door.yaml");
  EXPECT_DOUBLE_EQ(o.duration_s, 2.5);
  EXPECT_TRUE(own);
}

TEST(CommandLine, UsageErrorsNameTheOptionAndTheValue) {
  SharedOptions o;
  CommandLine line("test", "--config FILE", "A test.");
  AddSharedOptions(&line, &o);
  EXPECT_EQ(UsageErrorOf(&line, {"--config", "c.yaml", "--duration", "2s"}),
            "--duration needs a number > 0, not '2s'");
  EXPECT_EQ(UsageErrorOf(&line, {"--config", "c.yaml", "--duration", "-1"}),
            "--duration needs a number > 0, not '-1'");
  EXPECT_EQ(UsageErrorOf(&line, {"--config", "c.yaml", "--duration", ""}),
            "--duration needs a number > 0, not ''");
  EXPECT_EQ(UsageErrorOf(&line, {"--config", "c.yaml", "--duration", "nan"}),
            "--duration needs a number > 0, not 'nan'");
  EXPECT_EQ(UsageErrorOf(&line, {"--config", "c.yaml", "--set"}),
            "--set needs a value (KEY=VALUE)");
  EXPECT_EQ(UsageErrorOf(&line, {"--set", "a=1"}), "--config FILE is missing");
  EXPECT_EQ(UsageErrorOf(&line, {"--config", "c.yaml", "--bogus"}), "unknown option '--bogus'");
  EXPECT_EQ(UsageErrorOf(&line, {"--config", "c.yaml", "extra"}), "unexpected argument 'extra'");
}

TEST(CommandLine, PositionalsInOrderAndRestWithChoices) {
  std::string file;
  std::string out;
  std::vector<std::string> requests;
  bool json = false;
  CommandLine line("tool run", "FILE [OUT] [REQUEST ...]", "A test.");
  line.Positional("FILE", &file, "the input");
  line.Positional("OUT", &out, "the output", false);
  line.Rest("REQUEST", &requests, "requests", false, {"enable", "damp"});
  line.Flag("--json", &json, "JSON");
  EXPECT_EQ(line.Parse({"a.qp", "--json", "b", "enable", "damp"}), Outcome::kRun);
  EXPECT_EQ(file, "a.qp");
  EXPECT_EQ(out, "b");
  EXPECT_EQ(requests, (std::vector<std::string>{"enable", "damp"}));
  EXPECT_TRUE(json);
  EXPECT_EQ(UsageErrorOf(&line, {}), "FILE is missing");
  EXPECT_EQ(UsageErrorOf(&line, {"a", "b", "fly"}),
            "unknown REQUEST 'fly' (expected enable, damp)");
  EXPECT_EQ(UsageErrorOf(&line, {"a", "--json=1"}), "--json takes no value");
  // After "--" a leading dash is an argument.
  file.clear();
  out.clear();
  EXPECT_EQ(line.Parse({"--", "-odd-name"}), Outcome::kRun);
  EXPECT_EQ(file, "-odd-name");
}

TEST(CommandLine, HelpDescribesEveryOptionInOneFormat) {
  std::string file;
  double rate = 100.0;
  CommandLine line("tool", "FILE [--rate HZ]", "Does a thing.");
  line.Positional("FILE", &file, "the input file");
  line.Number("--rate", "HZ", &rate, "publication rate [Hz]; default 100");
  testing::internal::CaptureStdout();
  EXPECT_EQ(line.Parse({"--rate", "x", "--help"}), Outcome::kHelp) << "--help comes first";
  const std::string help = testing::internal::GetCapturedStdout();
  EXPECT_EQ(help, line.Help());
  EXPECT_EQ(help.substr(0, help.find('\n')), "usage: tool FILE [--rate HZ]");
  EXPECT_NE(help.find("\n  FILE                    the input file\n"), std::string::npos) << help;
  EXPECT_NE(help.find("\n  --rate HZ               publication rate [Hz]; default 100\n"),
            std::string::npos)
      << help;
  EXPECT_NE(help.find("\n  --help "), std::string::npos) << help;
  EXPECT_NE(help.find("\n  --version "), std::string::npos) << help;
  for (std::size_t start = 0, end; (end = help.find('\n', start)) != std::string::npos;
       start = end + 1) {
    EXPECT_LE(end - start, 100u) << help.substr(start, end - start);
  }
}

TEST(CommandLine, VersionIsTheProjectsAndTheCommit) {
  CommandLine line("tool sub", "", "A test.");
  testing::internal::CaptureStdout();
  EXPECT_EQ(line.Parse({"--version"}), Outcome::kVersion);
  const std::string text = testing::internal::GetCapturedStdout();
  EXPECT_TRUE(std::regex_match(
      text, std::regex(R"(tool \d+\.\d+\.\d+ \(git ([0-9a-f]{12}(-dirty)?|unknown)\)\n)")))
      << text;
}

TEST(CommandSet, PicksTheCommandAndNamesTheKnownOnes) {
  CommandSet set("tool", "Two commands.");
  bool json = false;
  std::string file;
  set.Add("solve", "FILE [--json]", "solve it").Flag("--json", &json, "JSON");
  set.Add("compare", "FILE", "compare it").Positional("FILE", &file, "the file");
  std::string chosen;
  std::vector<std::string> args = {"tool", "compare", "x.qp"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  EXPECT_EQ(set.Parse(3, argv.data(), &chosen), Outcome::kRun);
  EXPECT_EQ(chosen, "compare");
  EXPECT_EQ(file, "x.qp");
  args[1] = "frobnicate";
  argv[1] = args[1].data();
  EXPECT_THROW(set.Parse(3, argv.data(), &chosen), UsageError);
  try {
    set.Parse(1, argv.data(), &chosen);
    ADD_FAILURE() << "no command is a usage error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "COMMAND is missing (solve, compare)");
  }
  const std::string help = set.Help();
  EXPECT_EQ(help.substr(0, help.find('\n')), "usage: tool solve FILE [--json]");
  EXPECT_NE(help.find("\ncommands:\n  solve "), std::string::npos) << help;
}

TEST(Main, UsageErrorExitsTwoAndOtherErrorsOne) {
  testing::internal::CaptureStderr();
  EXPECT_EQ(Main("tool", []() -> int { throw UsageError("--x is missing"); }), kExitUsage);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "tool: --x is missing (tool --help)\n");
  testing::internal::CaptureStderr();
  EXPECT_EQ(Main("tool", []() -> int { throw std::runtime_error("a.yaml:3: bad"); }),
            kExitRuntimeError);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "tool: a.yaml:3: bad\n");
  EXPECT_EQ(Main("tool", [] { return 0; }), kExitOk);
}

}  // namespace
}  // namespace wbcd::cli
