#pragma once
// The corpus of the controller's real QPs (test/data/qp_corpus/, README.md there: how it was
// dumped from wbcd-sim's door and wall missions), loaded by the QP benchmarks
// (tools/bench/qp_bench.cc) and the corpus test (test/qp/qp_corpus_test.cc): a tool-level helper
// beside wbcd-qp, so that a benchmark needs no test header (docs/architecture.md, "Layers").
// Loading allocates and throws wbc::ConfigError: call it outside guards and timed regions.

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "wbc/errors.h"
#include "wbc/qp/qp_file.h"

namespace wbc::qp::testing {

/// The corpus folders, relative to the source tree: every N-th tick of both missions, and the
/// consecutive ticks through the door release (the warm-start sequence).
inline constexpr const char* kCorpusSpreadDir = "test/data/qp_corpus/spread";
inline constexpr const char* kCorpusDoorReleaseDir = "test/data/qp_corpus/door_release";

/// One instance file of the corpus.
struct CorpusQp {
  std::string name;  ///< The file name (for example door_tick_007200.qp).
  QpProblem problem;
};

/// Every `*.qp` file of dir, in file-name order (the tick order: the names carry zero-padded
/// ticks). Throws wbc::ConfigError when dir holds no instance or a file does not parse.
inline std::vector<CorpusQp> LoadQpCorpus(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> paths;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    if (entry.is_regular_file() && entry.path().extension() == ".qp") paths.push_back(entry.path());
  }
  if (error) throw ConfigError(dir + ": cannot list the QP corpus: " + error.message());
  if (paths.empty()) throw ConfigError(dir + ": no .qp file in the QP corpus");
  std::sort(paths.begin(), paths.end());
  std::vector<CorpusQp> corpus;
  corpus.reserve(paths.size());
  for (const fs::path& path : paths) {
    corpus.push_back({path.filename().string(), ReadQpFile(path.string())});
  }
  return corpus;
}

}  // namespace wbc::qp::testing
