#pragma once
// Reads test/data/bad/manifest.txt: one broken file a line with the text its error must name.

#include <fstream>
#include <string>
#include <vector>

namespace wbcd::test {

struct BadCase {
  std::string file;      ///< name inside test/data/bad/
  std::string expected;  ///< substring the error message must contain
};

inline std::vector<BadCase> ReadBadCorpus(const std::string& manifest_path) {
  std::vector<BadCase> cases;
  std::ifstream in(manifest_path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t tab = line.find('\t');
    if (tab == std::string::npos) continue;
    cases.push_back({line.substr(0, tab), line.substr(tab + 1)});
  }
  return cases;
}

}  // namespace wbcd::test
