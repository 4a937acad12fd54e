#include "core/config/input_file.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/config/config_error.h"

namespace fs = std::filesystem;

namespace farm::core {

void check_input_file(const fs::path& file, std::string_view expected) {
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
    throw ConfigError(file.string(), "file", "cannot be looked up: " + ec.message());
  if (!fs::exists(st)) throw ConfigError(file.string(), "file", "does not exist");
  if (fs::is_directory(st))
    throw ConfigError(file.string(), "file", "is a directory, expected " + std::string(expected));
  if (!fs::is_regular_file(st))
    throw ConfigError(
        file.string(), "file",
        "is not a regular file (a device, a FIFO or a socket), expected " + std::string(expected));
  const std::uintmax_t bytes = fs::file_size(file, ec);
  if (ec) throw ConfigError(file.string(), "file", "cannot be read: " + ec.message());
  if (bytes > kMaxInputFileBytes)
    throw ConfigError(file.string(), "file",
                      "is " + std::to_string(bytes >> 20) + " MiB, larger than the " +
                          std::to_string(kMaxInputFileBytes >> 20) + " MiB an input file may be");
}

bool is_existing_file(const fs::path& path) noexcept {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && !ec;
}

bool is_existing_folder(const fs::path& path) noexcept {
  std::error_code ec;
  return fs::is_directory(path, ec) && !ec;
}

std::string read_input_file(const fs::path& file, std::string_view expected) {
  check_input_file(file, expected);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file.string(), "file", "cannot be opened for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(file.string(), "file", "read error");
  return text.str();
}

std::string printable_excerpt(std::string_view text, std::size_t max_chars) {
  std::string out;
  std::size_t shown = 0;
  for (const char c : text) {
    if (shown == max_chars) {
      out += "...";
      break;
    }
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      out += c;
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", byte);
      out += hex;
    }
    ++shown;
  }
  return out;
}

}  // namespace farm::core
