// `farmsim import-signal FILE --column NAME --out CSV`: one column of a time-series CSV as a
// signal file of configs/signals/, with its provenance in the header.
#include <cstdio>

#include "core/signals/signal.h"
#include "farmsim/commands/command.h"
#include "farmsim/lib/output_folder.h"

namespace fs = std::filesystem;

namespace farm::cli {
namespace {

class ImportSignalCommand final : public Command {
 public:
  explicit ImportSignalCommand(CLI::App& parent)
      : Command(parent.add_subcommand("import-signal",
                                      "convert a time-series CSV into configs/signals/")) {
    app_->add_option("file", file_, "input CSV")->required();
    app_->add_option("--out", out_, "output CSV")->required();
    app_->add_option("--time-column", time_column_, "time column name (default time_s)");
    app_->add_option("--column", value_column_, "value column name")->required();
    app_->add_option("--source", source_note_, "provenance note written into the header");
    app_->add_flag("--force", force_, "replace an existing output file farmsim did not write");
  }

  int run() override {
    sim::claim_output_file(out_, force_, "import-signal");
    const auto series = core::read_csv_series(file_, time_column_, value_column_);
    const std::vector<std::string> header = {
        "source: " + (source_note_.empty() ? file_.string() : source_note_),
        "converted by farmsim import-signal"};
    core::write_csv_series(out_, header, time_column_, value_column_, series);
    std::printf("wrote %s (%zu samples)\n", out_.string().c_str(), series.times_s.size());
    return 0;
  }

 private:
  fs::path file_, out_;
  std::string time_column_ = "time_s", value_column_, source_note_;
  bool force_ = false;
};

}  // namespace

std::unique_ptr<Command> add_import_signal_command(CLI::App& app) {
  return std::make_unique<ImportSignalCommand>(app);
}

}  // namespace farm::cli
