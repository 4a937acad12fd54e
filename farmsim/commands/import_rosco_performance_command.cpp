// `farmsim import-rosco-performance FILE --out CSV`: a ROSCO Cp_Ct_Cq table in the project's
// performance-table format, with its provenance in the header.
#include <cstdio>

#include "core/performance/performance_table.h"
#include "farmsim/commands/command.h"
#include "farmsim/lib/output_folder.h"

namespace fs = std::filesystem;

namespace farm::cli {
namespace {

class ImportRoscoPerformanceCommand final : public Command {
 public:
  explicit ImportRoscoPerformanceCommand(CLI::App& parent)
      : Command(parent.add_subcommand("import-rosco-performance",
                                      "convert a ROSCO Cp_Ct_Cq table to the project's CSV "
                                      "format")) {
    app_->add_option("file", rosco_file_, "ROSCO Cp_Ct_Cq.*.txt")->required();
    app_->add_option("--out", out_, "output CSV (configs/turbines/NAME_performance.csv)")
        ->required();
    app_->add_option("--source", source_note_, "provenance note written into the header");
    app_->add_flag("--force", force_, "replace an existing output file farmsim did not write");
  }

  int run() override {
    sim::claim_output_file(out_, force_, "import-rosco-performance");
    core::import_rosco_performance(rosco_file_, out_, source_note_);
    std::printf("wrote %s\n", out_.string().c_str());
    return 0;
  }

 private:
  fs::path rosco_file_, out_;
  std::string source_note_;
  bool force_ = false;
};

}  // namespace

std::unique_ptr<Command> add_import_rosco_performance_command(CLI::App& app) {
  return std::make_unique<ImportRoscoPerformanceCommand>(app);
}

}  // namespace farm::cli
