#pragma once
// ConfigError: the one exception type for bad input files (configs, tables, signals).
//
// Every message names the file, the place in it (a key path such as `tower.frequency_hz`, or
// `line 12`) and what was expected, so a user can fix the file without reading our code.
// The command-line front ends turn it into exit code 2.
#include <stdexcept>
#include <string>

namespace farm::core {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string where, std::string what_expected)
      : std::runtime_error(file + ": " + where + ": " + what_expected),
        file_(std::move(file)),
        where_(std::move(where)) {}

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }

 private:
  std::string file_;
  std::string where_;
};

// Exit code of every command-line tool for a configuration or input error.
inline constexpr int kConfigErrorExitCode = 2;

}  // namespace farm::core
