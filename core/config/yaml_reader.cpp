#include "core/config/yaml_reader.h"

#include <cmath>
#include <sstream>

namespace farm::core {

YAML::Node load_yaml_file(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) {
    throw ConfigError(file.string(), "file", "does not exist");
  }
  try {
    YAML::Node node = YAML::LoadFile(file.string());
    if (!node.IsMap()) throw ConfigError(file.string(), "top level", "expected a YAML mapping");
    return node;
  } catch (const YAML::Exception& e) {
    throw ConfigError(file.string(), "line " + std::to_string(e.mark.line + 1),
                      "YAML syntax error: " + e.msg);
  }
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_exclusive ? v <= min : v < min) return false;
  if (max_exclusive ? v >= max : v > max) return false;
  return true;
}

std::string Range::describe() const {
  std::ostringstream s;
  s << "a finite number";
  if (std::isfinite(min)) s << (min_exclusive ? " > " : " >= ") << min;
  if (std::isfinite(min) && std::isfinite(max)) s << " and";
  if (std::isfinite(max)) s << (max_exclusive ? " < " : " <= ") << max;
  return s.str();
}

YamlMap::YamlMap(YAML::Node node, std::filesystem::path file, std::string prefix)
    : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)) {
  if (!node_.IsMap()) {
    throw ConfigError(file_.string(), prefix_.empty() ? "top level" : prefix_,
                      "expected a mapping of keys to values");
  }
}

std::string YamlMap::key_path(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

void YamlMap::fail(const std::string& key, const std::string& expected) const {
  throw ConfigError(file_.string(), key_path(key), expected);
}

bool YamlMap::has(const std::string& key) const {
  return static_cast<bool>(node_[key]);
}

YAML::Node YamlMap::required(const std::string& key) const {
  YAML::Node n = node_[key];
  if (!n) fail(key, "missing required key");
  read_.insert(key);
  return n;
}

double YamlMap::number(const std::string& key, Range range) const {
  YAML::Node n = required(key);
  double v = 0.0;
  if (!n.IsScalar()) fail(key, "expected " + range.describe());
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected " + range.describe() + ", got '" + n.Scalar() + "'");
  }
  if (!range.contains(v)) fail(key, "expected " + range.describe() + ", got " + n.Scalar());
  return v;
}

double YamlMap::number_or(const std::string& key, double fallback, Range range) const {
  if (!has(key)) return fallback;
  return number(key, range);
}

int YamlMap::integer(const std::string& key, int min, int max) const {
  YAML::Node n = required(key);
  long long v = 0;
  const std::string expected =
      "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!n.IsScalar()) fail(key, expected);
  try {
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    fail(key, expected + ", got '" + n.Scalar() + "'");
  }
  if (v < min || v > max) fail(key, expected + ", got " + n.Scalar());
  return static_cast<int>(v);
}

int YamlMap::integer_or(const std::string& key, int fallback, int min, int max) const {
  if (!has(key)) return fallback;
  return integer(key, min, max);
}

std::uint64_t YamlMap::unsigned_integer(const std::string& key) const {
  YAML::Node n = required(key);
  if (!n.IsScalar() || n.Scalar().empty() || n.Scalar()[0] == '-') {
    fail(key, "expected a non-negative integer");
  }
  try {
    return n.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a non-negative integer, got '" + n.Scalar() + "'");
  }
}

bool YamlMap::boolean_or(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  YAML::Node n = required(key);
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false");
  }
}

std::string YamlMap::string(const std::string& key) const {
  YAML::Node n = required(key);
  if (!n.IsScalar() || n.Scalar().empty()) fail(key, "expected a non-empty string");
  return n.Scalar();
}

std::string YamlMap::string_or(const std::string& key, const std::string& fallback) const {
  if (!has(key)) return fallback;
  return string(key);
}

static std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

std::string YamlMap::choice(const std::string& key, const std::vector<std::string>& choices) const {
  std::string v = string(key);
  for (const auto& c : choices)
    if (c == v) return v;
  fail(key, "expected one of {" + join(choices) + "}, got '" + v + "'");
}

std::string YamlMap::choice_or(const std::string& key, const std::vector<std::string>& choices,
                               const std::string& fallback) const {
  if (!has(key)) return fallback;
  return choice(key, choices);
}

std::vector<double> YamlMap::numbers(const std::string& key, Range range,
                                     std::size_t min_size) const {
  YAML::Node n = required(key);
  const std::string expected = "expected a list of at least " + std::to_string(min_size) +
                               " numbers, each " + range.describe();
  if (!n.IsSequence() || n.size() < min_size) fail(key, expected);
  std::vector<double> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    try {
      v = n[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(key + "[" + std::to_string(i) + "]", expected);
    }
    if (!range.contains(v)) fail(key + "[" + std::to_string(i) + "]", expected);
    out.push_back(v);
  }
  return out;
}

std::filesystem::path YamlMap::path(const std::string& key) const {
  std::filesystem::path p = string(key);
  if (p.is_relative()) p = file_.parent_path() / p;
  return p.lexically_normal();
}

YamlMap YamlMap::map(const std::string& key) const {
  YAML::Node n = required(key);
  if (!n.IsMap()) fail(key, "expected a mapping of keys to values");
  return YamlMap(n, file_, key_path(key));
}

std::optional<YamlMap> YamlMap::optional_map(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return map(key);
}

YAML::Node YamlMap::node(const std::string& key) const {
  return required(key);
}

std::vector<YamlMap> YamlMap::list_of_maps(const std::string& key) const {
  YAML::Node n = required(key);
  if (!n.IsSequence()) fail(key, "expected a list of mappings");
  std::vector<YamlMap> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string item = key_path(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) throw ConfigError(file_.string(), item, "expected a mapping");
    out.emplace_back(n[i], file_, item);
  }
  return out;
}

void YamlMap::finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    if (!read_.count(key)) fail(key, "unknown key (misspelt, or not valid here)");
  }
}

}  // namespace farm::core
