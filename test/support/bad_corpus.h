#pragma once
// Reads test/data/bad/manifest.txt: one broken file a line with the text its error must name.

#include <cctype>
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

/// The cases of the manifest whose file ends with `extension` (".urdf", ".yaml").
inline std::vector<BadCase> BadCasesWithExtension(const std::string& manifest_path,
                                                  const std::string& extension) {
  std::vector<BadCase> out;
  for (const BadCase& c : ReadBadCorpus(manifest_path)) {
    if (c.file.size() > extension.size() &&
        c.file.compare(c.file.size() - extension.size(), extension.size(), extension) == 0) {
      out.push_back(c);
    }
  }
  return out;
}

/// A gtest parameter name from the file name (letters and digits, the rest '_').
inline std::string BadCaseName(const BadCase& c) {
  std::string name = c.file;
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
}

}  // namespace wbcd::test
