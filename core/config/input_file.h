#pragma once
// Input files are read only when they are regular files of bounded size, and text taken from
// them is made safe before it reaches a message.
//
// A device (`/dev/zero`), a FIFO or a directory given where a file is expected would otherwise
// read forever or fail with a library's message; an input file is at most kMaxInputFileBytes.
// Every error is a ConfigError naming the file.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace farm::core {

// Configs, tables and signals of real turbines and farms are kilobytes to a few megabytes.
inline constexpr std::uintmax_t kMaxInputFileBytes = 64u << 20;

// Throws ConfigError(file, "file", ...) unless `file` is a readable regular file of at most
// kMaxInputFileBytes; `expected` says what it should be ("a YAML file", "a table file").
void check_input_file(const std::filesystem::path& file, std::string_view expected);

// Whether `path` names an existing regular file, or folder (symlinks followed). Never throws: a
// name the system refuses to look up (longer than NAME_MAX, a file used as a folder) is simply
// not there, so a hostile config gets "does not exist" instead of a filesystem_error.
bool is_existing_file(const std::filesystem::path& path) noexcept;
bool is_existing_folder(const std::filesystem::path& path) noexcept;

// The whole file, after check_input_file.
std::string read_input_file(const std::filesystem::path& file, std::string_view expected);

// `text` fit for an error message: at most `max_chars` characters (then "..."), control and
// non-ASCII bytes shown as \xNN, so that a hostile cell can neither flood a terminal nor drive it.
std::string printable_excerpt(std::string_view text, std::size_t max_chars = 60);

}  // namespace farm::core
