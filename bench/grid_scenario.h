#pragma once
// The in-process farm the farm benchmarks share: a near-square grid of N DTU 10 MW at 5 D, 9 m/s
// from 270 deg (every turbine but the first column waked), greedy, 0.05 s control step, 1 s wake
// steps, the default wake model (defined in bench_farm.cpp).
#include "scenario/farm_scenario.h"

namespace farm::bench {

sim::FarmScenario grid_scenario(int n, double duration_s);

}  // namespace farm::bench
