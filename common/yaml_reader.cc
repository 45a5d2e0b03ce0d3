#include "common/yaml_reader.h"

#include <cmath>
#include <sstream>

#include "wbc/errors.h"

namespace wbcd {

using wbc::ConfigError;

namespace {
// "file:line", or "file (--set)" for a node an override created (it has no place in the file).
std::string At(const std::string& file, const YAML::Mark& mark) {
  return mark.is_null() ? file + " (--set)" : file + ":" + std::to_string(mark.line + 1);
}

std::string FormatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}
}  // namespace

YamlReader::YamlReader(const YAML::Node& node, std::string file, std::string path,
                       std::shared_ptr<DefaultsLog> defaults)
    : node_(node), file_(std::move(file)), path_(std::move(path)), defaults_(std::move(defaults)) {
  if (!node_.IsMap()) {
    throw ConfigError(At(file_, node_.Mark()) + ": " +
                      (path_.empty() ? std::string("document") : path_) + ": expected a mapping");
  }
  // yaml-cpp keeps the first of two equal keys silently: a duplicate is an error here.
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    if (!seen.insert(entry.first.Scalar()).second) {
      throw ConfigError(At(file_, entry.first.Mark()) + ": " + FullKey(entry.first.Scalar()) +
                        ": key appears twice");
    }
  }
}

YamlReader YamlReader::FromFile(const std::string& path, std::shared_ptr<DefaultsLog> defaults) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open configuration file");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) throw ConfigError(path + ": the file is empty");
  return YamlReader(root, path, "", std::move(defaults));
}

std::string YamlReader::FullKey(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

int YamlReader::LineOf(const std::string& key) const {
  if (!key.empty()) {
    for (const auto& entry : node_) {
      if (entry.first.Scalar() == key) return entry.first.Mark().line + 1;
    }
  }
  return node_.Mark().line + 1;
}

std::string YamlReader::Where(const std::string& key) const {
  const int line = LineOf(key);
  return (line > 0 ? file_ + ":" + std::to_string(line) : file_ + " (--set)") + ": " + FullKey(key);
}

void YamlReader::Fail(const std::string& key, const std::string& what) const {
  throw ConfigError(Where(key) + ": " + what);
}

bool YamlReader::Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

YAML::Node YamlReader::Get(const std::string& key) {
  consumed_.insert(key);
  return node_[key];
}

YAML::Node YamlReader::GetRequired(const std::string& key) {
  YAML::Node value = Get(key);
  if (!value || value.IsNull()) {
    throw ConfigError(At(file_, node_.Mark()) + ": " + FullKey(key) + ": required key is missing");
  }
  return value;
}

double YamlReader::ToDouble(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) Fail(key, "expected a number");
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value)) Fail(key, "expected a finite number, got '" + node.Scalar() + "'");
  return value;
}

void YamlReader::CheckRange(const std::string& key, double value, double min, double max) const {
  if (value < min || value > max) {
    Fail(key, FormatNumber(value) + " is out of range [" + FormatNumber(min) + ", " +
                  FormatNumber(max) + "]");
  }
}

void YamlReader::NoteDefault(const std::string& key, const std::string& value) const {
  if (defaults_) defaults_->push_back(FullKey(key) + " = " + value + " (default)");
}

double YamlReader::RequiredDouble(const std::string& key, double min, double max) {
  const double value = ToDouble(GetRequired(key), key);
  CheckRange(key, value, min, max);
  return value;
}

double YamlReader::OptionalDouble(const std::string& key, double fallback, double min, double max) {
  if (!Has(key)) {
    consumed_.insert(key);
    NoteDefault(key, FormatNumber(fallback));
    return fallback;
  }
  return RequiredDouble(key, min, max);
}

int YamlReader::RequiredInt(const std::string& key, int min, int max) {
  const YAML::Node node = GetRequired(key);
  if (!node.IsScalar()) Fail(key, "expected an integer");
  int value = 0;
  try {
    value = node.as<int>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected an integer, got '" + node.Scalar() + "'");
  }
  CheckRange(key, value, min, max);
  return value;
}

int YamlReader::OptionalInt(const std::string& key, int fallback, int min, int max) {
  if (!Has(key)) {
    consumed_.insert(key);
    NoteDefault(key, std::to_string(fallback));
    return fallback;
  }
  return RequiredInt(key, min, max);
}

bool YamlReader::OptionalBool(const std::string& key, bool fallback) {
  if (!Has(key)) {
    consumed_.insert(key);
    NoteDefault(key, fallback ? "true" : "false");
    return fallback;
  }
  const YAML::Node node = Get(key);
  if (!node.IsScalar()) Fail(key, "expected true or false");
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected true or false, got '" + node.Scalar() + "'");
  }
}

std::string YamlReader::RequiredString(const std::string& key) {
  const YAML::Node node = GetRequired(key);
  if (!node.IsScalar()) Fail(key, "expected a string");
  return node.Scalar();
}

std::string YamlReader::OptionalString(const std::string& key, const std::string& fallback) {
  if (!Has(key)) {
    consumed_.insert(key);
    NoteDefault(key, "'" + fallback + "'");
    return fallback;
  }
  return RequiredString(key);
}

namespace {
std::string JoinChoices(const std::vector<std::string>& allowed) {
  std::string out;
  for (const std::string& a : allowed) out += (out.empty() ? "" : " | ") + a;
  return out;
}
}  // namespace

std::string YamlReader::RequiredChoice(const std::string& key,
                                       const std::vector<std::string>& allowed) {
  const std::string value = RequiredString(key);
  for (const std::string& a : allowed) {
    if (a == value) return value;
  }
  Fail(key, "'" + value + "' is not one of " + JoinChoices(allowed));
}

std::string YamlReader::OptionalChoice(const std::string& key, const std::string& fallback,
                                       const std::vector<std::string>& allowed) {
  if (!Has(key)) {
    consumed_.insert(key);
    NoteDefault(key, fallback);
    return fallback;
  }
  return RequiredChoice(key, allowed);
}

std::vector<std::string> YamlReader::RequiredStringList(const std::string& key,
                                                        std::vector<int>* lines) {
  const YAML::Node node = GetRequired(key);
  if (!node.IsSequence()) Fail(key, "expected a list of strings");
  std::vector<std::string> out;
  for (const YAML::Node& item : node) {
    if (!item.IsScalar()) Fail(key, "expected a list of strings");
    out.push_back(item.Scalar());
    if (lines != nullptr) lines->push_back(item.Mark().line + 1);
  }
  return out;
}

Eigen::VectorXd YamlReader::RequiredVector(const std::string& key, int size, double min,
                                           double max) {
  const YAML::Node node = GetRequired(key);
  Eigen::VectorXd out(size);
  if (node.IsScalar()) {
    const double value = ToDouble(node, key);
    CheckRange(key, value, min, max);
    out.setConstant(value);
    return out;
  }
  if (!node.IsSequence()) Fail(key, "expected a number or a list of " + std::to_string(size));
  if (static_cast<int>(node.size()) != size) {
    Fail(key, "expected " + std::to_string(size) + " values, got " + std::to_string(node.size()));
  }
  for (int i = 0; i < size; ++i) {
    const double value = ToDouble(node[static_cast<std::size_t>(i)], key);
    CheckRange(key + "[" + std::to_string(i) + "]", value, min, max);
    out(i) = value;
  }
  return out;
}

Eigen::VectorXd YamlReader::OptionalVector(const std::string& key, int size, double fallback,
                                           double min, double max) {
  if (!Has(key)) {
    consumed_.insert(key);
    NoteDefault(key, FormatNumber(fallback));
    return Eigen::VectorXd::Constant(size, fallback);
  }
  return RequiredVector(key, size, min, max);
}

YamlReader YamlReader::RequiredMap(const std::string& key) {
  const YAML::Node node = GetRequired(key);
  if (!node.IsMap()) Fail(key, "expected a mapping");
  return YamlReader(node, file_, FullKey(key), defaults_);
}

std::vector<YamlReader> YamlReader::RequiredMapList(const std::string& key) {
  const YAML::Node node = GetRequired(key);
  if (!node.IsSequence()) Fail(key, "expected a list of mappings");
  std::vector<YamlReader> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string item_path = FullKey(key) + "[" + std::to_string(i) + "]";
    if (!node[i].IsMap()) {
      throw ConfigError(At(file_, node[i].Mark()) + ": " + item_path + ": expected a mapping");
    }
    out.emplace_back(node[i], file_, item_path, defaults_);
  }
  return out;
}

void YamlReader::Finish() const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (consumed_.count(key) == 0) {
      throw ConfigError(At(file_, entry.first.Mark()) + ": " + FullKey(key) + ": unknown key");
    }
  }
}

}  // namespace wbcd
