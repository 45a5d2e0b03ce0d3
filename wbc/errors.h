#pragma once
// The two error regimes of wbcd (docs/architecture.md, "Error regimes"):
//  - start-up and configuration: throw wbc::ConfigError with a message that names the file,
//    the line and the element or key, and the expected value; only main() catches it;
//  - inside the tick: noexcept functions that return a small status enum, never an exception.
// WBC_DEMAND is an always-on invariant check for programming errors (it aborts, it is not an
// error path for bad input).

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace wbc {

/// Error in a file or value given at start-up: URDF, YAML, state file, command line.
/// what() is one self-contained line: "FILE:LINE: ELEMENT: problem (expected ...)".
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace wbc

#define WBC_DEMAND(condition)                                                                \
  do {                                                                                       \
    if (!(condition)) {                                                                      \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                          \
    }                                                                                        \
  } while (false)
