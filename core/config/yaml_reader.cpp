#include "core/config/yaml_reader.h"

#include <cmath>
#include <sstream>

#include "core/config/input_file.h"

namespace farm::core {

namespace {

// Aliases share nodes, so a small file can name an enormous tree ("billion laughs"); the walk
// that checks a document stops past this many nodes, far above any real config.
constexpr std::size_t kMaxYamlNodes = 1u << 20;
constexpr int kMaxYamlDepth = 64;

// yaml-cpp keeps both entries of a repeated key and reads the first: a repeated key, anywhere,
// is an error, so that the value a user edited is never silently the one ignored.
void check_yaml_tree(const YAML::Node& node, const std::filesystem::path& file,
                     const std::string& path, int depth, std::size_t& nodes) {
  if (++nodes > kMaxYamlNodes)
    throw ConfigError(file.string(), "top level",
                      "expected a config of at most " + std::to_string(kMaxYamlNodes) +
                          " YAML nodes (aliases expand to more)");
  if (depth > kMaxYamlDepth)
    throw ConfigError(file.string(), path.empty() ? "top level" : path,
                      "expected at most " + std::to_string(kMaxYamlDepth) + " levels of nesting");
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      // Every reader takes keys as strings: a complex key ('? ' followed by a mapping or a
      // sequence) is refused here, where the file and the place can still be named.
      if (!kv.first.IsScalar())
        throw ConfigError(file.string(), path.empty() ? "top level" : printable_excerpt(path),
                          "expected plain keys, found a " +
                              std::string(kv.first.IsMap()        ? "mapping"
                                          : kv.first.IsSequence() ? "sequence"
                                                                  : "null") +
                              " used as a key (a '? ' complex key, line " +
                              std::to_string(kv.first.Mark().line + 1) + ")");
      const std::string key = kv.first.Scalar();
      const std::string where = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second)
        throw ConfigError(file.string(), printable_excerpt(where),
                          "a repeated key (each key may appear once in a mapping)");
      check_yaml_tree(kv.second, file, where, depth + 1, nodes);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check_yaml_tree(node[i], file, path + "[" + std::to_string(i) + "]", depth + 1, nodes);
  }
}

}  // namespace

YAML::Node load_yaml_file(const std::filesystem::path& file) {
  const std::string text = read_input_file(file, "a YAML file");
  // The number of documents comes from the markers, not from YAML::LoadAll: yaml-cpp 0.7's
  // LoadAll never returns on a document holding a stray ',' (the fuzzer found it; YAML::Load
  // returns a null node there).
  const int documents = count_yaml_documents(text);
  if (documents != 1)
    throw ConfigError(file.string(), "top level",
                      "expected one YAML document, found " + std::to_string(documents) +
                          (documents > 1 ? " (a '---' starts a second one)" : ""));
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file.string(), "line " + std::to_string(e.mark.line + 1),
                      "YAML syntax error: " + printable_excerpt(e.msg, 200));
  }
  if (!node.IsMap()) throw ConfigError(file.string(), "top level", "expected a YAML mapping");
  std::size_t nodes = 0;
  check_yaml_tree(node, file, "", 0, nodes);
  return node;
}

int count_yaml_documents(const std::string& text) {
  int documents = 0;
  bool open = false;  // inside a document, which was counted
  std::istringstream lines(text);
  std::string line;
  auto is_marker = [&line](const char* marker) {
    return line.compare(0, 3, marker) == 0 &&
           (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
  };
  while (std::getline(lines, line)) {
    if (is_marker("---")) {  // always starts a document, explicit even if empty
      ++documents;
      open = true;
    } else if (is_marker("...")) {
      open = false;
    } else {
      const auto first = line.find_first_not_of(" \t\r");
      const bool blank_or_comment = first == std::string::npos || line[first] == '#';
      const bool directive = !open && line[0] == '%';
      if (!blank_or_comment && !directive && !open) {  // a bare document's first content
        ++documents;
        open = true;
      }
    }
  }
  return documents;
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

namespace {
// The files being read on this thread, outermost first, as given and as resolved.
struct FileBeingRead {
  std::filesystem::path given, resolved;
};
thread_local std::vector<FileBeingRead> files_being_read;

std::filesystem::path resolved_path(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::path r = std::filesystem::weakly_canonical(p, ec);
  return ec ? std::filesystem::absolute(p).lexically_normal() : r;
}
}  // namespace

struct YamlMap::Reading {
  explicit Reading(const std::filesystem::path& file) : resolved(resolved_path(file)) {
    files_being_read.push_back({file, resolved});
  }
  ~Reading() {
    for (auto it = files_being_read.end(); it != files_being_read.begin();) {
      --it;
      if (it->resolved == resolved) {
        files_being_read.erase(it);
        break;
      }
    }
  }
  Reading(const Reading&) = delete;
  Reading& operator=(const Reading&) = delete;
  std::filesystem::path resolved;
};

YamlMap::YamlMap(YAML::Node node, std::filesystem::path file, std::string prefix)
    : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)) {
  if (!node_.IsMap()) {
    throw ConfigError(file_.string(), prefix_.empty() ? "top level" : prefix_,
                      "expected a mapping of keys to values");
  }
  if (prefix_.empty()) reading_ = std::make_shared<Reading>(file_);
}

void YamlMap::refuse_file_being_read(const std::string& key, const std::filesystem::path& file,
                                     const std::string& expected) const {
  const std::filesystem::path target = resolved_path(file);
  if (target == resolved_path(file_)) {
    fail(key, "refers to " + printable_excerpt(file_.string(), 200) + " itself (expected " +
                  expected + ")");
  }
  for (std::size_t i = 0; i < files_being_read.size(); ++i) {
    if (files_being_read[i].resolved != target) continue;
    std::string chain;
    for (std::size_t j = i; j < files_being_read.size(); ++j)
      chain += printable_excerpt(files_being_read[j].given.string(), 200) + " -> ";
    chain += printable_excerpt(file.string(), 200);
    fail(key, "refers to " + printable_excerpt(file.string(), 200) +
                  ", which is being read already (" + chain + "; expected " + expected + ")");
  }
}

std::string YamlMap::key_path(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

void YamlMap::fail(const std::string& key, const std::string& expected) const {
  throw ConfigError(file_.string(), printable_excerpt(key_path(key), 120), expected);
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
    fail(key, "expected " + range.describe() + ", got '" + printable_excerpt(n.Scalar()) + "'");
  }
  if (!range.contains(v))
    fail(key, "expected " + range.describe() + ", got " + printable_excerpt(n.Scalar()));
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
    fail(key, expected + ", got '" + printable_excerpt(n.Scalar()) + "'");
  }
  if (v < min || v > max) fail(key, expected + ", got " + printable_excerpt(n.Scalar()));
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
    fail(key, "expected a non-negative integer, got '" + printable_excerpt(n.Scalar()) + "'");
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
  fail(key, "expected one of {" + join(choices) + "}, got '" + printable_excerpt(v) + "'");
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

std::filesystem::path YamlMap::path(const std::string& key, const std::string& expected) const {
  std::filesystem::path p = string(key);
  if (p.is_relative()) p = file_.parent_path() / p;
  p = p.lexically_normal();
  refuse_file_being_read(key, p, expected);
  return p;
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
