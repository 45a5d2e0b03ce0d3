// The QP instance file format: round trip, the data files, and the error messages.
#include "wbc/qp/qp_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tools/qp/random_qp.h"
#include "wbc/errors.h"
#include "wbc/qp/active_set_solver.h"

namespace wbc::qp {
namespace {

const std::string kDataDir = std::string(WBCD_TEST_DATA_DIR) + "/qp/";

// The message of the ConfigError thrown by ReadQpFile(path), or "" if none was thrown.
std::string ReadError(const std::string& path) {
  try {
    ReadQpFile(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string ParseError(const std::string& text) {
  try {
    ParseQpText(text, "text");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool Contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

TEST(QpFile, RoundTripIsExact) {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    SCOPED_TRACE(seed);
    QpProblem p = testing::MakeControllerQp(seed);
    p.lA(3) = -std::numeric_limits<double>::infinity();
    p.ub(5) = std::numeric_limits<double>::infinity();
    const QpProblem q = ParseQpText(FormatQpText(p), "round trip");
    EXPECT_EQ(q.dims(), p.dims());
    EXPECT_EQ(q.H, p.H);
    EXPECT_EQ(q.g, p.g);
    EXPECT_EQ(q.Aeq, p.Aeq);
    EXPECT_EQ(q.beq, p.beq);
    EXPECT_EQ(q.A, p.A);
    EXPECT_EQ(q.lA, p.lA);
    EXPECT_EQ(q.uA, p.uA);
    EXPECT_EQ(q.lb, p.lb);
    EXPECT_EQ(q.ub, p.ub);
  }
}

TEST(QpFile, WriteThenRead) {
  const QpProblem p = testing::MakeControllerQp(3);
  const std::string path = ::testing::TempDir() + "qp_file_test.qp";
  WriteQpFile(p, path);
  const QpProblem q = ReadQpFile(path);
  EXPECT_EQ(q.A, p.A);
  EXPECT_EQ(q.uA, p.uA);
}

TEST(QpFile, ReadsTheSmallExample) {
  const QpProblem p = ReadQpFile(kDataDir + "small.qp");
  ASSERT_EQ(p.dims(), (QpDimensions{3, 1, 2}));
  EXPECT_EQ(p.g(1), -2.0);
  EXPECT_EQ(p.lA(1), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(p.uA(0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(p.uA(1), 0.25);
  ActiveSetSolver solver(p.dims());
  QpResult r(p.dims());
  EXPECT_EQ(solver.Solve(p, &r), QpStatus::kOptimal);
}

TEST(QpFile, ControllerDataFileSolves) {
  const QpProblem p = ReadQpFile(kDataDir + "controller_seed1.qp");
  ASSERT_EQ(p.dims(), testing::kControllerDims);
  ActiveSetSolver solver(p.dims());
  QpResult r(p.dims());
  EXPECT_EQ(solver.Solve(p, &r), QpStatus::kOptimal);
  EXPECT_GT(r.active.size(), 0);
}

TEST(QpFile, ErrorsNameTheLineAndTheProblem) {
  struct Case {
    const char* file;
    const char* line;
    const char* what;
  };
  const Case cases[] = {
      {"row_length.qp", ":8: ", "H row 1: expected 3 numbers, found 2"},
      {"truncated.qp", ":12: ", "unexpected end of file"},
      {"bad_number.qp", ":10: ", "bad number '-2.0.5' in g[1]"},
      {"bad_version.qp", ":4: ", "unsupported format version '7'"},
      {"bad_dims.qp", ":5: ", "bad NUM_INEQ '-2'"},
      {"vector_length.qp", ":17: ", "lA: expected 2 numbers, found 1"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = kDataDir + "bad/" + c.file;
    const std::string message = ReadError(path);
    EXPECT_TRUE(Contains(message, path + c.line)) << message;
    EXPECT_TRUE(Contains(message, c.what)) << message;
  }
  EXPECT_TRUE(Contains(ReadError(kDataDir + "does_not_exist.qp"), "cannot open")) << "missing";
}

TEST(QpFile, MoreMalformedTexts) {
  EXPECT_TRUE(Contains(ParseError(""), "text:0: unexpected end of file"));
  EXPECT_TRUE(Contains(ParseError("# only a comment\n"), "unexpected end of file"));
  EXPECT_TRUE(Contains(ParseError("hello\n"), "text:1: not a QP instance file"));
  EXPECT_TRUE(Contains(ParseError("wbcd-qp 1\ndims 2 0\n"), "text:2: dims: expected 3 integers"));
  EXPECT_TRUE(Contains(ParseError("wbcd-qp 1\ndims 0 0 0\n"), "NUM_VARS must be at least 1"));
  EXPECT_TRUE(Contains(ParseError("wbcd-qp 1\ndims 99999 0 99999\n"), "too large"));
  EXPECT_TRUE(Contains(ParseError("wbcd-qp 1\ndims 1 0 0\nG\n"), "text:3: expected section 'H'"));
  EXPECT_TRUE(Contains(ParseError("wbcd-qp 1\ndims 1 0 0\nH\n1e999\n"), "out of range"));
  EXPECT_TRUE(Contains(ParseError("wbcd-qp 1\ndims 1 0 0\nH\n+-1\n"), "bad number '+-1'"));
  EXPECT_TRUE(Contains(ParseError("wbcd-qp 1\ndims 1 0 0\nH\n1\ng 0\nAeq\nbeq\nA\nlA\nuA\n"
                                  "lb -1\nub 1\nend\nextra\n"),
                       "text:14: unexpected content after 'end'"));
  // Comments, blank lines, '+' signs and 'nan' are accepted (the solver rejects the NaN).
  const QpProblem p = ParseQpText(
      "wbcd-qp 1 # header\n\ndims 1 0 0\nH\n+2 # comment\ng nan\nAeq\nbeq\nA\nlA\nuA\n"
      "lb -inf\nub +inf\nend\n",
      "text");
  EXPECT_EQ(p.H(0, 0), 2.0);
  EXPECT_TRUE(std::isnan(p.g(0)));
  ActiveSetSolver solver(p.dims());
  QpResult r(p.dims());
  EXPECT_EQ(solver.Solve(p, &r), QpStatus::kInvalidInput);
}

}  // namespace
}  // namespace wbc::qp
