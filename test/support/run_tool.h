#pragma once
// Runs a command-line tool as a user would, for the tools' tests: stdout and stderr together or
// apart, and the exit status (-1 if the process did not exit normally, e.g. it crashed).

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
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

/// The whole file, "" if it cannot be read.
inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct SplitRun {
  int exit_code;
  std::string out;
  std::string err;
};

/// `command_line` through /bin/sh with stdin from /dev/null, stdout and stderr apart: the
/// command-line convention (docs/tools.md) says which of the two each message goes to.
inline SplitRun RunCommandSplit(const std::string& command_line) {
  const std::string base =
      (std::filesystem::temp_directory_path() / ("wbcd_run." + std::to_string(getpid()))).string();
  const std::string out = base + ".out";
  const std::string err = base + ".err";
  const int status = std::system((command_line + " >" + out + " 2>" + err + " </dev/null").c_str());
  SplitRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadFile(out), ReadFile(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

}  // namespace wbcd::test
