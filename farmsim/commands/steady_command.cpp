// `farmsim steady FARM --wind-speed U --direction D`: the steady wake model over a wind rose, a
// CSV row per turbine, speed and direction.
#include <cstdio>
#include <stdexcept>

#include "core/config/config_error.h"
#include "farmsim/commands/command.h"
#include "farmsim/lib/steady_farm.h"

namespace fs = std::filesystem;

namespace farm::cli {
namespace {

class SteadyCommand final : public Command {
 public:
  explicit SteadyCommand(CLI::App& parent)
      : Command(parent.add_subcommand("steady",
                                      "steady wake-model evaluation of a farm (wind-rose "
                                      "sweeps)")) {
    app_->add_option("farm", farm_file_, "farm YAML (ours or FLORIS input)")->required();
    app_->add_option("--wind-speed", speeds_, "m/s, or start:stop:step")->required();
    app_->add_option("--direction", directions_, "deg (270 = from west), or start:stop:step")
        ->required();
    app_->add_option("--ti", ti_, "ambient turbulence intensity (default 0.06)");
    app_->add_option("--model", model_,
                     "gauss | jensen | empirical_gauss (default: the farm file's)")
        ->check(CLI::IsMember({"gauss", "jensen", "empirical_gauss"}));
    app_->add_option("--out", out_, "CSV file (default: standard output)");
    app_->add_option("--controllers", controller_dir_,
                     "folder of controller YAMLs by type name, for types without a power/thrust "
                     "table (default: <farm folder>/../controllers)");
  }

  int run() override {
    const auto farm = core::load_farm_config(farm_file_);
    std::vector<double> u, d;
    try {
      u = sim::parse_sweep(speeds_);
      for (double x : sim::parse_sweep(directions_)) {
        if (x < 0 || x > 360)
          throw std::invalid_argument("direction " + std::to_string(x) + " outside [0, 360]");
        if (x < 360) d.push_back(x);
      }
    } catch (const std::invalid_argument& e) {
      throw core::ConfigError("command line", "--wind-speed/--direction", e.what());
    }
    if (static_cast<double>(u.size()) * static_cast<double>(d.size()) >
        static_cast<double>(sim::kMaxSteadyCases))
      throw core::ConfigError("command line", "--wind-speed/--direction",
                              "at most " + std::to_string(sim::kMaxSteadyCases) +
                                  " speed x direction cases, got " + std::to_string(u.size()) +
                                  " x " + std::to_string(d.size()));
    if (!(ti_ >= 0 && ti_ <= 0.5))
      throw core::ConfigError("command line", "--ti", "expected a TI in [0, 0.5]");
    const auto rows = sim::evaluate_steady_farm(farm, u, d, ti_, model_, controller_dir_);
    std::FILE* f = out_.empty() ? stdout : std::fopen(out_.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + out_.string());
    const bool sweep = u.size() > 1 || d.size() > 1;
    std::fprintf(f, "%sid,x_m,y_m,wind_m_s,power_kW,ct,ti\n",
                 sweep ? "wind_speed_m_s,direction_deg," : "");
    for (const auto& r : rows) {
      if (sweep) std::fprintf(f, "%.6g,%.6g,", r.wind_speed_m_s, r.direction_deg);
      std::fprintf(f, "%d,%.6g,%.6g,%.6f,%.3f,%.6f,%.5f\n", r.id, r.x_m, r.y_m, r.wind_m_s,
                   r.power_kW, r.ct, r.turbulence_intensity);
    }
    if (!out_.empty()) {
      std::fclose(f);
      std::printf("wrote %s (%zu rows: %zu speeds x %zu directions x %zu turbines)\n", out_.c_str(),
                  rows.size(), u.size(), d.size(), farm.turbines.size());
    }
    return 0;
  }

 private:
  fs::path farm_file_, out_, controller_dir_;
  std::string speeds_, directions_, model_;
  double ti_ = 0.06;
};

}  // namespace

std::unique_ptr<Command> add_steady_command(CLI::App& app) {
  return std::make_unique<SteadyCommand>(app);
}

}  // namespace farm::cli
