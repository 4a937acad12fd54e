#pragma once
// Recorder: turns the samples of a farm run — measurements, truth, commands, statuses and the
// farm controller's farm status — into the results (farm.csv and turbine_NN.csv series, the
// summary with per-turbine metrics and the farm's tracking metrics). The in-process runner and
// the DDS recorder feed it the same samples in the same order, so their results are identical.
// Rows go to the series as they are recorded (SeriesOutput: CSV files written row by row in the
// run's staging folder, and/or columns kept in memory); the metrics are accumulated step by step.
// With CSV files alone, what it holds does not grow with the run's duration, but for the 10 s
// grid of farm demand and power that the PJM score of a dispatching farm controller needs
// (farmctl::FarmMetricsAccumulator: 16 B per 10 s of run).
#include <optional>
#include <vector>

#include "farm_controller/dispatch/farm_metrics.h"
#include "recorder/results/farm_run_result.h"
#include "recorder/results/summary.h"
#include "scenario/farm_scenario.h"
#include "transport/bus.h"

namespace farm::sim {

class Recorder {
 public:
  // Throws std::runtime_error naming a CSV file that cannot be created.
  Recorder(const FarmScenario& scenario, const SeriesOutput& output);

  // True if step k has a FarmStatus (a dispatch step of a dispatching farm controller).
  bool expects_farm_status(long k) const;
  // Step k's samples, one per turbine in farm order; `farm_status` when expects_farm_status(k).
  void add(long k, const std::vector<transport::TurbineMeasurement>& measurements,
           const std::vector<transport::PlantTruth>& truths,
           const std::vector<transport::TurbineCommand>& commands,
           const std::vector<transport::TurbineStatus>& statuses,
           const transport::FarmStatus* farm_status);
  long steps_recorded() const { return next_step_; }

  // The results after the last step; `reports` (any order) give the solver and rejection
  // counters. A run that ended early (complete = false) still gets its series and metrics. The
  // CSV files are closed (complete) when it returns.
  FarmRunResult finish(const std::vector<transport::ParticipantReport>& reports, bool complete);

 private:
  const FarmScenario& s_;
  std::size_t n_;
  long next_step_ = 0;
  FarmRunResult result_;
  std::vector<TurbineMetrics> metrics_;
  std::vector<bool> with_limit_;
  double demand_w_ = 0, redistributed_w_ = 0, available_at_start_w_ = 0;
  double farm_energy_j_ = 0, farm_power_sum_w_ = 0, last_farm_power_w_ = 0;
  std::optional<farmctl::FarmMetricsAccumulator> farm_metrics_;
  std::vector<double> final_ct_;
  std::vector<double> row_;
};

}  // namespace farm::sim
