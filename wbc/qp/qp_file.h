#pragma once
// QP instance files: one problem with its sizes in a versioned text format (docs/qp.md,
// "Instance files"). Used by wbcd-qp, the tests and the controller's problem dumps.
// Start-up regime: errors throw wbc::ConfigError "FILE:LINE: what".

#include <string>
#include <string_view>

#include "wbc/qp/qp_problem.h"

namespace wbc::qp {

/// The format version written and accepted by this code.
inline constexpr int kQpFileVersion = 1;

/// Parses an instance. \param[in] text The file contents. \param[in] source_name The name used
/// in error messages (usually the path). Throws wbc::ConfigError naming the line and the problem
/// on bad syntax, bad numbers, wrong counts, too large sizes or truncation.
QpProblem ParseQpText(std::string_view text, const std::string& source_name);

/// Reads and parses the file at path. Throws wbc::ConfigError.
QpProblem ReadQpFile(const std::string& path);

/// Formats a problem; numbers are written with 17 significant digits, so parsing the text gives
/// back the same doubles. Infinite bounds are written as inf / -inf.
std::string FormatQpText(const QpProblem& problem);

/// Writes FormatQpText(problem) to path. Throws wbc::ConfigError if the file cannot be written.
void WriteQpFile(const QpProblem& problem, const std::string& path);

}  // namespace wbc::qp
