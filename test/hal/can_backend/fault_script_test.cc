// wbcd-rig's fault script (sim_backend/rig/fault_script.h): the syntax, and errors that name
// file and line.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "sim_backend/rig/fault_script.h"

namespace rig {
namespace {

TEST(FaultScriptTest, ParsesEveryCommandSortedByTime) {
  const std::string text =
      "# a comment\n"
      "at 3.0 silence lf_haa\n"
      "at 2 fault lf_wheel 0x2310   # drive fault\n"
      "\n"
      "at 5.5 flood leg_lf 0.25\n"
      "at 6 bus-off leg_rh\n"
      "at 7 restart leg_rh\n"
      "at 8 report\n"
      "at 9 quit\n";
  const std::vector<FaultCommand> s = ParseFaultScript(text, "f.txt");
  ASSERT_EQ(s.size(), 7u);
  EXPECT_EQ(s[0].action, FaultAction::kDriveFault);
  EXPECT_EQ(s[0].code, 0x2310);
  EXPECT_EQ(s[0].target, "lf_wheel");
  EXPECT_DOUBLE_EQ(s[0].at_s, 2.0);
  EXPECT_EQ(s[0].where, "f.txt:3");
  EXPECT_EQ(s[1].action, FaultAction::kSilence);
  EXPECT_EQ(s[2].action, FaultAction::kFlood);
  EXPECT_DOUBLE_EQ(s[2].duration_s, 0.25);
  EXPECT_EQ(s[6].action, FaultAction::kQuit);
}

TEST(FaultScriptTest, StdinCommandsHaveNoTime) {
  const FaultCommand c = ParseFaultCommand("emcy arm_2 4310", false, "stdin");
  EXPECT_EQ(c.action, FaultAction::kEmcy);
  EXPECT_EQ(c.code, 4310);  // decimal without 0x
  EXPECT_DOUBLE_EQ(c.at_s, 0.0);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseFaultScript(text, "f.txt");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(FaultScriptTest, ErrorsNameFileLineAndWhat) {
  EXPECT_EQ(ErrorOf("at 1 explode lf_haa\n").rfind("f.txt:1: unknown command 'explode'", 0), 0u);
  EXPECT_NE(ErrorOf("\nat x fault a 1\n").find("f.txt:2: time 'x'"), std::string::npos);
  EXPECT_NE(ErrorOf("at 1 fault lf_wheel\n").find("fault takes 2 argument(s), got 1"),
            std::string::npos);
  EXPECT_NE(ErrorOf("at 1 fault lf_wheel 0x12345\n").find("not a 16-bit number"),
            std::string::npos);
  EXPECT_NE(ErrorOf("fault lf_wheel 1\n").find("expected \"at SECONDS"), std::string::npos);
  EXPECT_NE(ErrorOf("at -1 quit\n").find("not a number >= 0"), std::string::npos);
}

}  // namespace
}  // namespace rig
