#include "wbc/qp/qp_file.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "wbc/errors.h"

namespace wbc::qp {
namespace {

// Size limits keep a hostile file from asking for gigabytes (the parser is fuzzed).
constexpr long kMaxDim = 100000;
constexpr long kMaxEntries = 4000000;

// Reads significant lines (comments start with '#', blank lines are skipped) and reports
// errors with the line number.
class LineReader {
 public:
  LineReader(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  /// Next significant line split into tokens; false at the end of the text.
  bool Next(std::vector<std::string_view>* tokens) {
    while (pos_ < text_.size()) {
      const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
      std::string_view line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_;
      if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
        line = line.substr(0, hash);
      }
      tokens->clear();
      std::size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && IsSpace(line[i])) ++i;
        std::size_t j = i;
        while (j < line.size() && !IsSpace(line[j])) ++j;
        if (j > i) tokens->push_back(line.substr(i, j - i));
        i = j;
      }
      if (!tokens->empty()) return true;
    }
    return false;
  }

  /// Next significant line, or an "unexpected end of file" error saying what was expected.
  void Expect(std::vector<std::string_view>* tokens, const std::string& what) {
    if (!Next(tokens)) Fail("unexpected end of file (truncated?): expected " + what);
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw ConfigError(name_ + ":" + std::to_string(line_) + ": " + what);
  }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }

  std::string_view text_;
  const std::string& name_;
  std::size_t pos_ = 0;
  int line_ = 0;
};

std::string Quote(std::string_view token) {
  constexpr std::size_t kMaxShown = 40;
  std::string s(token.substr(0, kMaxShown));
  if (token.size() > kMaxShown) s += "...";
  return "'" + s + "'";
}

double ParseNumber(std::string_view token, const LineReader& reader, const std::string& where) {
  std::string_view t = token;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (t.empty() || ec == std::errc::invalid_argument || ptr != t.data() + t.size() ||
      (!t.empty() && (t.front() == '+' || t.front() == '-') && token.front() == '+')) {
    reader.Fail("bad number " + Quote(token) + " in " + where);
  }
  if (ec == std::errc::result_out_of_range) {
    reader.Fail("number " + Quote(token) + " out of range in " + where);
  }
  return value;
}

long ParseDim(std::string_view token, const LineReader& reader, const char* what) {
  long value = -1;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || ptr != token.data() + token.size() || value < 0 || value > kMaxDim) {
    reader.Fail("bad " + std::string(what) + " " + Quote(token) + " (expected an integer in [0, " +
                std::to_string(kMaxDim) + "])");
  }
  return value;
}

void ExpectKeyword(const std::vector<std::string_view>& tokens, std::string_view keyword,
                   const LineReader& reader) {
  if (tokens.front() != keyword) {
    reader.Fail("expected section '" + std::string(keyword) + "', found " + Quote(tokens.front()));
  }
}

// A vector section: "NAME v1 ... vk" on one line.
void ReadVector(LineReader* reader, std::vector<std::string_view>* tokens, const char* name,
                Eigen::VectorXd* out) {
  reader->Expect(tokens, std::string("section '") + name + "'");
  ExpectKeyword(*tokens, name, *reader);
  const std::size_t found = tokens->size() - 1;
  if (found != static_cast<std::size_t>(out->size())) {
    reader->Fail(std::string(name) + ": expected " + std::to_string(out->size()) +
                 " numbers, found " + std::to_string(found));
  }
  for (Eigen::Index i = 0; i < out->size(); ++i) {
    (*out)(i) = ParseNumber((*tokens)[static_cast<std::size_t>(i) + 1], *reader,
                            std::string(name) + "[" + std::to_string(i) + "]");
  }
}

// A matrix section: "NAME" alone, then one line per row.
void ReadMatrix(LineReader* reader, std::vector<std::string_view>* tokens, const char* name,
                Eigen::MatrixXd* out) {
  reader->Expect(tokens, std::string("section '") + name + "'");
  ExpectKeyword(*tokens, name, *reader);
  if (tokens->size() != 1) {
    reader->Fail(std::string(name) + ": the section line holds no numbers (rows follow on " +
                 "their own lines)");
  }
  for (Eigen::Index r = 0; r < out->rows(); ++r) {
    const std::string row_name = std::string(name) + " row " + std::to_string(r);
    reader->Expect(tokens, row_name + " (" + std::to_string(out->rows()) + " rows expected)");
    if (tokens->size() != static_cast<std::size_t>(out->cols())) {
      reader->Fail(row_name + ": expected " + std::to_string(out->cols()) + " numbers, found " +
                   std::to_string(tokens->size()));
    }
    for (Eigen::Index c = 0; c < out->cols(); ++c) {
      (*out)(r, c) = ParseNumber((*tokens)[static_cast<std::size_t>(c)], *reader,
                                 row_name + " column " + std::to_string(c));
    }
  }
}

void AppendNumber(double v, std::string* out) {
  if (std::isnan(v)) {
    *out += "nan";
  } else if (std::isinf(v)) {
    *out += v > 0 ? "inf" : "-inf";
  } else {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    *out += buffer;
  }
}

void AppendVector(const char* name, const Eigen::VectorXd& v, std::string* out) {
  *out += name;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    *out += ' ';
    AppendNumber(v(i), out);
  }
  *out += '\n';
}

void AppendMatrix(const char* name, const Eigen::MatrixXd& m, std::string* out) {
  *out += name;
  *out += '\n';
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (c > 0) *out += ' ';
      AppendNumber(m(r, c), out);
    }
    *out += '\n';
  }
}

}  // namespace

QpProblem ParseQpText(std::string_view text, const std::string& source_name) {
  LineReader reader(text, source_name);
  std::vector<std::string_view> tokens;
  reader.Expect(&tokens, "the header 'wbcd-qp " + std::to_string(kQpFileVersion) + "'");
  if (tokens.size() != 2 || tokens[0] != "wbcd-qp") {
    reader.Fail("not a QP instance file: expected the header 'wbcd-qp " +
                std::to_string(kQpFileVersion) + "'");
  }
  if (tokens[1] != std::to_string(kQpFileVersion)) {
    reader.Fail("unsupported format version " + Quote(tokens[1]) + " (this build reads " +
                std::to_string(kQpFileVersion) + ")");
  }
  reader.Expect(&tokens, "'dims NUM_VARS NUM_EQ NUM_INEQ'");
  ExpectKeyword(tokens, "dims", reader);
  if (tokens.size() != 4) {
    reader.Fail("dims: expected 3 integers (NUM_VARS NUM_EQ NUM_INEQ), found " +
                std::to_string(tokens.size() - 1));
  }
  const long n = ParseDim(tokens[1], reader, "NUM_VARS");
  const long meq = ParseDim(tokens[2], reader, "NUM_EQ");
  const long m = ParseDim(tokens[3], reader, "NUM_INEQ");
  if (n == 0) reader.Fail("dims: NUM_VARS must be at least 1");
  if (n * (n + meq + m) > kMaxEntries) {
    reader.Fail("dims: problem too large (n (n + meq + m) > " + std::to_string(kMaxEntries) + ")");
  }
  QpProblem p(QpDimensions{static_cast<int>(n), static_cast<int>(meq), static_cast<int>(m)});
  ReadMatrix(&reader, &tokens, "H", &p.H);
  ReadVector(&reader, &tokens, "g", &p.g);
  ReadMatrix(&reader, &tokens, "Aeq", &p.Aeq);
  ReadVector(&reader, &tokens, "beq", &p.beq);
  ReadMatrix(&reader, &tokens, "A", &p.A);
  ReadVector(&reader, &tokens, "lA", &p.lA);
  ReadVector(&reader, &tokens, "uA", &p.uA);
  ReadVector(&reader, &tokens, "lb", &p.lb);
  ReadVector(&reader, &tokens, "ub", &p.ub);
  reader.Expect(&tokens, "'end'");
  ExpectKeyword(tokens, "end", reader);
  if (tokens.size() != 1 || reader.Next(&tokens)) {
    reader.Fail("unexpected content after 'end'");
  }
  return p;
}

QpProblem ReadQpFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ":0: cannot open QP instance file");
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) throw ConfigError(path + ":0: read error");
  return ParseQpText(contents.str(), path);
}

std::string FormatQpText(const QpProblem& p) {
  const QpDimensions d = p.dims();
  std::string out;
  out += "# wbcd QP instance (format: docs/qp.md)\n";
  out += "# minimize 1/2 x'Hx + g'x  s.t.  Aeq x = beq,  lA <= A x <= uA,  lb <= x <= ub\n";
  out += "wbcd-qp " + std::to_string(kQpFileVersion) + "\n";
  out += "dims " + std::to_string(d.num_vars) + " " + std::to_string(d.num_eq) + " " +
         std::to_string(d.num_ineq) + "\n";
  AppendMatrix("H", p.H, &out);
  AppendVector("g", p.g, &out);
  AppendMatrix("Aeq", p.Aeq, &out);
  AppendVector("beq", p.beq, &out);
  AppendMatrix("A", p.A, &out);
  AppendVector("lA", p.lA, &out);
  AppendVector("uA", p.uA, &out);
  AppendVector("lb", p.lb, &out);
  AppendVector("ub", p.ub, &out);
  out += "end\n";
  return out;
}

void WriteQpFile(const QpProblem& problem, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw ConfigError(path + ":0: cannot open for writing");
  out << FormatQpText(problem);
  out.close();
  if (!out) throw ConfigError(path + ":0: write error");
}

}  // namespace wbc::qp
