#include "daemon/config/command_line.h"

#include <cstdlib>

#include "wbc/errors.h"

namespace wbcd {

bool ParseSharedOption(int argc, char** argv, int* i, const char* usage, SharedOptions* out) {
  const std::string arg = argv[*i];
  std::string* text = nullptr;
  std::vector<std::string>* list = nullptr;
  if (arg == "--config") {
    text = &out->config;
  } else if (arg == "--sim-world") {
    text = &out->sim_world;
  } else if (arg == "--set") {
    list = &out->overrides;
  } else if (arg == "--set-can") {
    list = &out->can_overrides;
  } else if (arg != "--duration") {
    return false;
  }
  if (*i + 1 >= argc) throw wbc::ConfigError(arg + " needs a value; " + usage);
  const std::string value = argv[++*i];
  if (text != nullptr) {
    *text = value;
  } else if (list != nullptr) {
    list->push_back(value);
  } else {
    char* end = nullptr;
    out->duration_s = std::strtod(value.c_str(), &end);
    if (*end != '\0' || !(out->duration_s > 0.0)) {  // "" parses as 0
      throw wbc::ConfigError("--duration needs seconds > 0, not '" + value + "'");
    }
  }
  return true;
}

void RequireConfig(const SharedOptions& options, const char* usage) {
  if (options.config.empty()) throw wbc::ConfigError(std::string("--config is missing; ") + usage);
}

}  // namespace wbcd
