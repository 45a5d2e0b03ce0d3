#pragma once
// Runs a command-line tool as a user would, for the tools' tests: stdout and stderr together, and
// the exit status (-1 if the process did not exit normally, e.g. it crashed).

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace wbcd::test {

struct ToolRun {
  int exit_code;
  std::string output;
};

inline ToolRun RunCommand(const std::string& command_line) {
  const std::string command = command_line + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed: " + command};
  std::string output;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

}  // namespace wbcd::test
