#pragma once
// Paths of the source tree's configs for tests.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace farm::test {

inline std::filesystem::path source_dir() {
  return FARM_SOURCE_DIR;
}
inline std::filesystem::path config(const std::string& rel) {
  return source_dir() / "configs" / rel;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// A fresh, empty temporary folder for one test; the test removes it (a ScratchDir, in
// scratch_dir.h, removes itself).
inline std::filesystem::path temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() /
           ("farm_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace farm::test

namespace farm::test {

// Copies a shipped scenario into `dir`, with its relative config paths made absolute, so a
// test can edit it without touching the source tree.
inline std::filesystem::path scenario_copy(const std::string& scenario,
                                           const std::filesystem::path& dir,
                                           const std::string& file_name) {
  std::string text = read_file(config("scenarios/" + scenario));
  const std::string abs = (source_dir() / "configs").string() + "/";
  for (std::size_t pos = 0; (pos = text.find("../", pos)) != std::string::npos;) {
    text.replace(pos, 3, abs);
    pos += abs.size();
  }
  const auto p = dir / file_name;
  write_file(p, text);
  return p;
}

}  // namespace farm::test
