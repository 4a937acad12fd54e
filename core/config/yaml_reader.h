#pragma once
// Strict YAML reading: every key is either read or reported as unknown.
//
// A YamlMap wraps one YAML mapping of one file. Reading a key marks it as known; `finish()`
// then rejects any key that no reader asked for, so typos never pass silently. Every error is a
// ConfigError naming the file and the full key path (`tower.damping_ratio`).
//
// Files that name files: while the top-level YamlMap of a file exists (or a copy of it), the file
// is "being read" on this thread. A key that names a file being read — the very file it is in,
// or one further up the chain of files that led here (scenario -> farm -> turbine -> ...) — is
// refused: "FILE: KEY: refers to FILE itself (expected a controller file)", or "refers to OTHER,
// which is being read already (A -> B -> OTHER; expected ...)". A file reached twice side by
// side (two turbines of one type) is not a cycle and is read as before.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/config/config_error.h"

namespace farm::core {

// Loads a YAML file; a missing file or a syntax error is a ConfigError.
YAML::Node load_yaml_file(const std::filesystem::path& file);
// The documents of a YAML stream, counted on its markers (YAML 1.2, 9.1: "---" or "..." at the
// start of a line, followed by white space or the line's end, never inside content): every
// "---" starts one, and so does the first content line (not blank, a comment or a directive)
// outside any document; "..." ends one.
int count_yaml_documents(const std::string& text);

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;

  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static Range closed(double lo, double hi) { return {lo, hi}; }
  bool contains(double v) const;
  std::string describe() const;
};

class YamlMap {
 public:
  // `prefix` is the key path of this mapping inside the file ("" at the top level).
  YamlMap(YAML::Node node, std::filesystem::path file, std::string prefix = "");

  bool has(const std::string& key) const;
  double number(const std::string& key, Range range = {}) const;
  double number_or(const std::string& key, double fallback, Range range = {}) const;
  int integer(const std::string& key, int min = std::numeric_limits<int>::min(),
              int max = std::numeric_limits<int>::max()) const;
  int integer_or(const std::string& key, int fallback, int min = std::numeric_limits<int>::min(),
                 int max = std::numeric_limits<int>::max()) const;
  std::uint64_t unsigned_integer(const std::string& key) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  // A string that must be one of `choices`.
  std::string choice(const std::string& key, const std::vector<std::string>& choices) const;
  std::string choice_or(const std::string& key, const std::vector<std::string>& choices,
                        const std::string& fallback) const;
  std::vector<double> numbers(const std::string& key, Range range = {},
                              std::size_t min_size = 1) const;
  // A path value, resolved relative to the folder of this file. `expected` says what the file
  // should be ("a controller file"), for the error when it is a file being read.
  std::filesystem::path path(const std::string& key,
                             const std::string& expected = "another file") const;
  // Throws ConfigError at `key` if `file` is a file being read (see above).
  void refuse_file_being_read(const std::string& key, const std::filesystem::path& file,
                              const std::string& expected) const;
  YamlMap map(const std::string& key) const;
  std::optional<YamlMap> optional_map(const std::string& key) const;
  // The raw node of a key, marked as read (for values parsed elsewhere, e.g. signals).
  YAML::Node node(const std::string& key) const;
  std::vector<YamlMap> list_of_maps(const std::string& key) const;

  // Throws if any key of this mapping was never read.
  void finish() const;

  const std::filesystem::path& file() const { return file_; }
  std::string key_path(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& expected) const;

 private:
  YAML::Node required(const std::string& key) const;

  struct Reading;  // this file's entry in the thread's files being read

  YAML::Node node_;
  std::filesystem::path file_;
  std::shared_ptr<Reading> reading_;  // top-level maps only
  std::string prefix_;
  mutable std::set<std::string> read_;
};

}  // namespace farm::core
