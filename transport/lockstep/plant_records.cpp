#include "transport/lockstep/plant_records.h"

#include <algorithm>

#include "transport/lockstep/record_blocks.h"

namespace farm::transport::lockstep {

using transport::kPlantRecordTurbines;

std::size_t plant_record_blocks(std::size_t n) {
  return record_blocks(n, kPlantRecordTurbines);
}

void pack_plant_records(std::int64_t k, const std::vector<transport::TurbineMeasurement>& m,
                        const std::vector<transport::TurbineCommand>& cmd,
                        const std::vector<transport::PlantTruth>& truth,
                        std::vector<transport::PlantRecord>& out) {
  const std::size_t n = m.size();
  out.assign(plant_record_blocks(n), transport::PlantRecord{});
  for (std::size_t b = 0; b < out.size(); ++b) {
    auto& r = out[b];
    r.block = static_cast<std::uint16_t>(b);
    r.step = k;
    const std::size_t first = b * kPlantRecordTurbines;
    r.count = static_cast<std::uint8_t>(std::min(kPlantRecordTurbines, n - first));
    for (std::size_t j = 0; j < r.count; ++j) {
      r.measurements[j] = m[first + j];
      r.commands[j] = cmd[first + j];
      r.truths[j] = truth[first + j];
    }
  }
}

std::optional<std::pair<transport::lockstep::Rejection, std::string>> check_plant_record(
    const transport::PlantRecord& r, const std::vector<std::uint16_t>& ids) {
  using transport::lockstep::Rejection;
  if (auto bad = check_record_block(r.block, r.count, ids.size(), kPlantRecordTurbines)) return bad;
  const std::size_t first = static_cast<std::size_t>(r.block) * kPlantRecordTurbines;
  for (std::size_t j = 0; j < r.count; ++j) {
    const auto id = ids[first + j];
    if (r.measurements[j].turbine_id != id || r.commands[j].turbine_id != id ||
        r.truths[j].turbine_id != id)
      return std::pair{Rejection::kOutOfRange,
                       "entry " + std::to_string(j) + " is not turbine " + std::to_string(id)};
    if (r.measurements[j].step != r.step || r.commands[j].step != r.step ||
        r.truths[j].step != r.step)
      return std::pair{Rejection::kOutOfRange,
                       "entry " + std::to_string(j) + " is not of step " + std::to_string(r.step)};
    if (auto bad = transport::lockstep::check_measurement(r.measurements[j])) return bad;
    if (auto bad = transport::lockstep::check_command(r.commands[j])) return bad;
  }
  return std::nullopt;
}

}  // namespace farm::transport::lockstep
