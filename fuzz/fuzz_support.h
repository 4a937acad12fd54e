#pragma once
// What the loader fuzz targets share: the input bytes become a file beside a copy of the shipped
// configs, and the loader's one documented error type is the only way out that is not a finding.
//
// A target's LLVMFuzzerTestOneInput calls fuzz_loader(data, size, folder, name, load):
//  * the bytes are written to <scratch>/configs/<folder>/<name>, where <scratch> is a temporary
//    folder made once per process whose configs/ links every shipped file of the repository's
//    configs/ (so an input's relative paths, `../turbines/nrel5mw.yaml`, resolve as they do for
//    the shipped file it came from);
//  * load(path) runs; a core::ConfigError (bad input, named file, key and what was expected) is
//    the documented outcome and ends the run normally;
//  * any other exception is a finding: its type and message are printed and the process aborts,
//    which libFuzzer reports as a crash and saves the input. Sanitizer reports, crashes and hangs
//    (-timeout) are findings through libFuzzer itself.
// FARM_SOURCE_DIR (compile definition) is the repository root.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "core/config/config_error.h"

namespace farm::fuzz {

namespace fs = std::filesystem;

// The scratch folder's configs/, made on first use and removed at exit.
inline const fs::path& scratch_configs() {
  static const fs::path configs = [] {
    std::string templ = (fs::temp_directory_path() / "farm_fuzz_XXXXXX").string();
    if (!mkdtemp(templ.data())) {
      std::perror("fuzz: mkdtemp");
      std::abort();
    }
    static const fs::path root = templ;
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(root, ec);
    });
    const fs::path source = fs::path(FARM_SOURCE_DIR) / "configs";
    const fs::path out = root / "configs";
    fs::create_directories(out);
    // configs/<folder>/ is a real folder (inputs are written into it) whose entries link the
    // shipped files and folders.
    for (const auto& folder : fs::directory_iterator(source)) {
      if (!folder.is_directory()) continue;
      const fs::path target = out / folder.path().filename();
      fs::create_directories(target);
      for (const auto& entry : fs::directory_iterator(folder.path()))
        fs::create_symlink(entry.path(), target / entry.path().filename());
    }
    return out;
  }();
  return configs;
}

// Writes the bytes to configs/<folder>/<name> of the scratch folder and returns its path.
inline fs::path write_input(const std::uint8_t* data, std::size_t size, const std::string& folder,
                            const std::string& name) {
  const fs::path file = scratch_configs() / folder / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::perror("fuzz: writing the input");
    std::abort();
  }
  return file;
}

[[noreturn]] inline void finding(const char* what_kind, const char* type, const char* what) {
  std::fprintf(stderr, "fuzz: FINDING: %s %s escaped the loader: %s\n", what_kind, type, what);
  std::abort();
}

// Runs load(path) on the input written as configs/<folder>/<name>; ConfigError is the only
// accepted failure.
template <class Load>
int fuzz_loader(const std::uint8_t* data, std::size_t size, const std::string& folder,
                const std::string& name, Load&& load) {
  const fs::path file = write_input(data, size, folder, name);
  try {
    load(file);
  } catch (const core::ConfigError& e) {
    // The documented outcome for bad input, as long as it says which file.
    if (e.file().empty()) finding("ConfigError", "naming no file", e.what());
  } catch (const std::exception& e) {
    finding("exception", typeid(e).name(), e.what());
  } catch (...) {
    finding("exception", "of a non-std type", "");
  }
  return 0;
}

}  // namespace farm::fuzz
