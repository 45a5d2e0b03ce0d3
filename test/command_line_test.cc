// The options wbcd and wbcd-rig share (daemon/config/command_line.h).
#include "daemon/config/command_line.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "wbc/errors.h"

namespace wbcd {
namespace {

constexpr const char* kUsage = "usage: test --config FILE";

// Parses `args` (argv[0] is added) as a program with one option of its own, --own.
SharedOptions Parse(std::vector<std::string> args, int* own = nullptr) {
  args.insert(args.begin(), "test");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  SharedOptions o;
  const int argc = static_cast<int>(argv.size());
  for (int i = 1; i < argc; ++i) {
    if (ParseSharedOption(argc, argv.data(), &i, kUsage, &o)) continue;
    if (std::string(argv[static_cast<std::size_t>(i)]) != "--own") {
      throw wbc::ConfigError("unexpected");
    }
    if (own != nullptr) ++*own;
  }
  RequireConfig(o, kUsage);
  return o;
}

std::string ErrorOf(std::vector<std::string> args) {
  try {
    Parse(std::move(args));
  } catch (const wbc::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(CommandLine, TakesTheSharedOptionsAndLeavesTheOthers) {
  int own = 0;
  const SharedOptions o = Parse({"--set", "a=1", "--config", "c.yaml", "--own", "--set-can", "b=2",
                                 "--set", "c=3", "--sim-world", "door.yaml", "--duration", "2.5"},
                                &own);
  EXPECT_EQ(o.config, "c.yaml");
  EXPECT_EQ(o.overrides, (std::vector<std::string>{"a=1", "c=3"}));
  EXPECT_EQ(o.can_overrides, (std::vector<std::string>{"b=2"}));
  EXPECT_EQ(o.sim_world, "door.yaml");
  EXPECT_DOUBLE_EQ(o.duration_s, 2.5);
  EXPECT_EQ(own, 1);
}

TEST(CommandLine, BadInputNamesTheOption) {
  EXPECT_EQ(ErrorOf({"--config", "c.yaml", "--duration", "2s"}),
            "--duration needs seconds > 0, not '2s'");
  EXPECT_EQ(ErrorOf({"--config", "c.yaml", "--duration", "-1"}),
            "--duration needs seconds > 0, not '-1'");
  EXPECT_EQ(ErrorOf({"--config", "c.yaml", "--duration", ""}),
            "--duration needs seconds > 0, not ''");
  EXPECT_EQ(ErrorOf({"--config", "c.yaml", "--set"}),
            std::string("--set needs a value; ") + kUsage);
  EXPECT_EQ(ErrorOf({"--set", "a=1"}), std::string("--config is missing; ") + kUsage);
}

}  // namespace
}  // namespace wbcd
