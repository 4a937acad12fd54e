#pragma once
// Folders farmsim writes, and the one rule for them: farmsim only ever removes what it made.
//
// - A results folder is recognised by the manifest.json that farmsim wrote in it: generator
//   "farmsim", a format version and a run id, and the list of the files it wrote. Nothing else
//   (a file that happens to be named manifest.json) makes a folder replaceable.
// - A results folder is written in a fresh staging folder beside its place, created exclusively
//   (mkdtemp), then swapped in; the previous results go to another fresh folder, removed after
//   the swap. A results folder that holds anything farmsim did not write is not replaced.
// - The folders of the other commands (studies, deployments) carry a farmsim-output.json marker;
//   a folder without it is written into only with --force, and then only farmsim's own files.
// Errors are core::ConfigError naming the folder and the option that chose it.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace farm::sim {

inline constexpr const char* kGenerator = "farmsim";
inline constexpr int kResultsFormatVersion = 1;

// True when `dir` holds a manifest.json that farmsim wrote.
bool is_results_folder(const std::filesystem::path& dir);

// `name` as one path component: letters, digits, '.', '_' and '-' kept, anything else '_', no
// leading dot, at most 100 characters; never empty, "." or "..".
std::string safe_path_component(const std::string& name);

// A new folder `parent/.STEM-XXXXXX`, created exclusively (it never existed before).
std::filesystem::path make_unique_folder(const std::filesystem::path& parent,
                                         const std::string& stem);

// Throws unless `out_dir` is missing or a results folder farmsim may replace: called before a
// run starts, so that a run is never done for nothing.
void check_results_destination(const std::filesystem::path& out_dir);

// The staging folder of one results folder. Throws if `final_dir` exists and is not a results
// folder farmsim may replace. Removed unless committed.
class ResultsStaging {
 public:
  explicit ResultsStaging(const std::filesystem::path& final_dir);
  ~ResultsStaging();
  ResultsStaging(const ResultsStaging&) = delete;
  ResultsStaging& operator=(const ResultsStaging&) = delete;

  const std::filesystem::path& dir() const { return staging_; }
  // Writes `manifest` (with generator, format version, run id and the files now in the staging
  // folder) and swaps the staging folder into place; returns the final path.
  std::filesystem::path commit(nlohmann::json manifest, const std::string& run_id);

 private:
  std::filesystem::path final_, staging_;
  bool committed_ = false;
};

// The output folder of a study or a deployment: created with a farmsim-output.json marker when
// missing; an existing one must carry the marker unless `force`.
void claim_output_folder(const std::filesystem::path& dir, bool force, const std::string& command);

// An output file of an import command: an existing file is replaced only if farmsim wrote it
// (its first lines say "farmsim") or with `force`.
void claim_output_file(const std::filesystem::path& file, bool force, const std::string& command);

}  // namespace farm::sim
