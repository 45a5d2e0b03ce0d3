#pragma once
// YamlReader: typed, strict access to one YAML mapping, for the start-up configuration.
// Every error names the file, the line and the full key ("wbcd.yaml:12: controller.friction_mu:
// 1.7 is out of range [0, 1.5]"). Unknown keys are errors: Finish() reports any key that no one
// asked for, so that a typo never silently falls back to a default.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace wbcd {

/// Record of the defaults a loader applied ("key = value"), for `--print-defaults`.
using DefaultsLog = std::vector<std::string>;

class YamlReader {
 public:
  /// \param node  a mapping node
  /// \param file  the file it came from (for messages)
  /// \param path  the dotted key path of `node` ("" for the document root)
  YamlReader(const YAML::Node& node, std::string file, std::string path,
             std::shared_ptr<DefaultsLog> defaults);

  /// Loads `path` and returns a reader of its root mapping. Throws wbc::ConfigError.
  static YamlReader FromFile(const std::string& path, std::shared_ptr<DefaultsLog> defaults);

  bool Has(const std::string& key) const;

  double RequiredDouble(const std::string& key, double min, double max);
  double OptionalDouble(const std::string& key, double fallback, double min, double max);
  int RequiredInt(const std::string& key, int min, int max);
  int OptionalInt(const std::string& key, int fallback, int min, int max);
  bool OptionalBool(const std::string& key, bool fallback);
  std::string RequiredString(const std::string& key);
  std::string OptionalString(const std::string& key, const std::string& fallback);
  /// A string that must be one of `allowed`.
  std::string RequiredChoice(const std::string& key, const std::vector<std::string>& allowed);
  std::string OptionalChoice(const std::string& key, const std::string& fallback,
                             const std::vector<std::string>& allowed);
  /// A sequence of strings; `lines` (optional) receives each entry's line number.
  std::vector<std::string> RequiredStringList(const std::string& key, std::vector<int>* lines);
  /// A scalar (broadcast to `size`) or a sequence of exactly `size` numbers, each in range.
  Eigen::VectorXd RequiredVector(const std::string& key, int size, double min, double max);
  Eigen::VectorXd OptionalVector(const std::string& key, int size, double fallback, double min,
                                 double max);

  YamlReader RequiredMap(const std::string& key);
  /// The entries of a sequence of mappings.
  std::vector<YamlReader> RequiredMapList(const std::string& key);

  /// Throws if the mapping has keys that were never read.
  void Finish() const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  /// 1-based line of `key` (of this mapping if key is empty); 0 for one a --set created.
  int LineOf(const std::string& key) const;
  std::string Where(const std::string& key) const;
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

 private:
  YAML::Node Get(const std::string& key);
  YAML::Node GetRequired(const std::string& key);
  std::string FullKey(const std::string& key) const;
  double ToDouble(const YAML::Node& node, const std::string& key) const;
  void CheckRange(const std::string& key, double value, double min, double max) const;
  void NoteDefault(const std::string& key, const std::string& value) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<DefaultsLog> defaults_;
  std::set<std::string> consumed_;
};

}  // namespace wbcd
