#include "recorder/results/farm_run_result.h"

#include <xxhash.h>

#include <cstdio>

namespace farm::sim {

std::uint64_t FarmRunResult::hash() const {
  std::uint64_t h[2];
  XXH3_state_t* st = XXH3_createState();
  XXH3_64bits_reset(st);
  h[0] = farm.hash();
  XXH3_64bits_update(st, &h[0], sizeof h[0]);
  for (const auto& t : turbines) {
    h[1] = t.hash();
    XXH3_64bits_update(st, &h[1], sizeof h[1]);
  }
  const std::uint64_t out = XXH3_64bits_digest(st);
  XXH3_freeState(st);
  return out;
}

std::string turbine_csv_name(int turbine_id) {
  char name[32];
  std::snprintf(name, sizeof name, "turbine_%02d.csv", turbine_id);
  return name;
}

}  // namespace farm::sim
