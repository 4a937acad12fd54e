#include "farmsim/lib/output_folder.h"

#include <stdlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>

#include "core/config/config_error.h"
#include "core/config/input_file.h"

namespace fs = std::filesystem;

namespace farm::sim {
namespace {

constexpr const char* kMarker = "farmsim-output.json";

nlohmann::json read_json_or_null(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec) || fs::file_size(file, ec) > (16u << 20)) return nullptr;
  std::ifstream in(file, std::ios::binary);
  return nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
}

bool written_by_farmsim(const nlohmann::json& j) {
  return j.is_object() && j.value("generator", "") == kGenerator && j.contains("format_version") &&
         j["format_version"].is_number_integer() && j.contains("run_id") && j["run_id"].is_string();
}

void write_json(const fs::path& file, const nlohmann::json& j) {
  std::ofstream out(file);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

// What a results folder holds that its manifest does not list (the services' logs, moved in
// after the swap, are farmsim's too).
std::vector<std::string> foreign_entries(const fs::path& dir, const nlohmann::json& manifest) {
  std::set<std::string> ours{"manifest.json", "logs"};
  if (manifest.contains("files") && manifest["files"].is_array())
    for (const auto& f : manifest["files"])
      if (f.is_string()) ours.insert(f.get<std::string>());
  std::vector<std::string> foreign;
  for (const auto& e : fs::directory_iterator(dir))
    if (!ours.count(e.path().filename().string())) foreign.push_back(e.path().filename().string());
  std::sort(foreign.begin(), foreign.end());
  return foreign;
}

std::string folder_of(const fs::path& out_dir) {
  fs::path p = fs::absolute(out_dir).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();
  return p.string();
}

}  // namespace

bool is_results_folder(const fs::path& dir) {
  return written_by_farmsim(read_json_or_null(dir / "manifest.json"));
}

std::string safe_path_component(const std::string& name) {
  std::string out;
  for (const char c : name.substr(0, 100)) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '-';
    out += keep ? c : '_';
  }
  while (!out.empty() && out.front() == '.') out.front() = '_';
  return out.empty() ? std::string("scenario") : out;
}

fs::path make_unique_folder(const fs::path& parent, const std::string& stem) {
  fs::create_directories(parent);
  std::string name(1, '.');
  name.append(safe_path_component(stem)).append("-XXXXXX");
  std::string pattern = (parent / name).string();
  if (!::mkdtemp(pattern.data()))
    throw std::runtime_error("cannot create a folder in " + parent.string() + ": " +
                             std::strerror(errno));
  return pattern;
}

void check_results_destination(const fs::path& out_dir) {
  const fs::path final_dir = folder_of(out_dir);
  std::error_code ec;
  if (!fs::exists(final_dir, ec)) return;
  const nlohmann::json manifest = read_json_or_null(final_dir / "manifest.json");
  if (!fs::is_directory(final_dir) || !written_by_farmsim(manifest))
    throw core::ConfigError("command line", "--out",
                            "a new folder or a results folder farmsim wrote; " +
                                final_dir.string() +
                                " exists and is not one (no manifest.json written by farmsim): "
                                "nothing was written or removed");
  const auto foreign = foreign_entries(final_dir, manifest);
  if (!foreign.empty())
    throw core::ConfigError(
        "command line", "--out",
        "a results folder holding only what farmsim wrote; " + final_dir.string() + " also holds " +
            core::printable_excerpt(foreign.front(), 80) +
            (foreign.size() > 1 ? " and " + std::to_string(foreign.size() - 1) + " more" : "") +
            ": move it away or choose another folder (nothing was written or removed)");
}

ResultsStaging::ResultsStaging(const fs::path& final_dir) : final_(folder_of(final_dir)) {
  check_results_destination(final_);
  staging_ = make_unique_folder(final_.parent_path(), final_.filename().string() + ".staging");
}

ResultsStaging::~ResultsStaging() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // ours: made by make_unique_folder, never a user's path
}

fs::path ResultsStaging::commit(nlohmann::json manifest, const std::string& run_id) {
  manifest["generator"] = kGenerator;
  manifest["format_version"] = kResultsFormatVersion;
  manifest["run_id"] = run_id;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(staging_)) files.push_back(e.path().filename());
  files.push_back("manifest.json");
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  manifest["files"] = files;
  write_json(staging_ / "manifest.json", manifest);
  // The previous results (checked in the constructor) move into a fresh folder of ours first, so
  // that the swap never removes a path a user could own.
  fs::path previous;
  if (fs::exists(final_)) {
    previous = make_unique_folder(final_.parent_path(), final_.filename().string() + ".previous");
    fs::rename(final_, previous / "results");
  }
  fs::rename(staging_, final_);
  committed_ = true;
  if (!previous.empty()) fs::remove_all(previous);
  return final_;
}

void claim_output_folder(const fs::path& dir, bool force, const std::string& command) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    fs::create_directories(dir);
    write_json(dir / kMarker, {{"generator", kGenerator},
                               {"format_version", kResultsFormatVersion},
                               {"run_id", command},
                               {"command", command}});
    return;
  }
  if (!fs::is_directory(dir))
    throw core::ConfigError("command line", "--out",
                            "a folder; " + dir.string() + " exists and is not a folder");
  if (written_by_farmsim(read_json_or_null(dir / kMarker)) || force) return;
  throw core::ConfigError("command line", "--out",
                          "a new folder or one farmsim made; " + dir.string() +
                              " exists and farmsim did not create it (no " + kMarker +
                              "): choose a new folder, or pass --force to write farmsim's files "
                              "into it (nothing else in it is touched)");
}

void claim_output_file(const fs::path& file, bool force, const std::string& command) {
  std::error_code ec;
  if (!fs::exists(file, ec) || force) return;
  if (!fs::is_regular_file(file))
    throw core::ConfigError("command line", "--out",
                            "a file; " + file.string() + " exists and is not a regular file");
  std::ifstream in(file);
  std::string line;
  for (int k = 0; k < 5 && std::getline(in, line); ++k)
    if (line.find("farmsim import-") != std::string::npos ||
        line.find("# farm-cosim rotor performance table") != std::string::npos)
      return;
  throw core::ConfigError("command line", "--out",
                          "a new file or one farmsim wrote; " + file.string() +
                              " exists and farmsim did not write it: choose another name, or "
                              "pass --force to replace it (" +
                              command + ")");
}

}  // namespace farm::sim
