#pragma once
// FarmRunResult: what a farm run gives, however it ran (in-process or over DDS): the farm's and
// every turbine's series, the summary, and the wake field for the layout plot. The series are
// wherever the run's SeriesOutput put them (CSV files in the staging folder, columns in memory);
// their hashes and statistics are there either way.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "recorder/results/time_series.h"

namespace farm::sim {

struct FarmRunResult {
  TimeSeries farm{std::vector<std::string>{}};  // Time_s, FarmPwr_kW, FarmPwrRef_kW, ...
  std::vector<TimeSeries> turbines;             // one per turbine, the single-turbine channels
  nlohmann::json summary;
  // Hub-height wind on a grid around the layout at the end of the run, for the layout plot
  // (x_m, y_m, wind_m_s per point); empty for farms of more than 30 turbines.
  std::vector<std::array<double, 3>> wake_field;
  std::uint64_t hash() const;  // over every series, in order
};

// The results folder's file names of a farm run's series.
inline constexpr const char* kFarmCsvName = "farm.csv";
std::string turbine_csv_name(int turbine_id);  // turbine_NN.csv

}  // namespace farm::sim
