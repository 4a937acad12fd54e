#include "transport/lockstep/status_records.h"

#include <algorithm>

#include "transport/lockstep/record_blocks.h"

namespace farm::transport::lockstep {

using transport::kStatusRecordTurbines;

std::size_t status_record_blocks(std::size_t n) {
  return record_blocks(n, kStatusRecordTurbines);
}

void pack_status_records(std::int64_t k, const std::vector<transport::TurbineStatus>& statuses,
                         std::vector<transport::StatusRecord>& out) {
  const std::size_t n = statuses.size();
  out.assign(status_record_blocks(n), transport::StatusRecord{});
  for (std::size_t b = 0; b < out.size(); ++b) {
    auto& r = out[b];
    r.block = static_cast<std::uint16_t>(b);
    r.step = k;
    const std::size_t first = b * kStatusRecordTurbines;
    r.count = static_cast<std::uint8_t>(std::min(kStatusRecordTurbines, n - first));
    for (std::size_t j = 0; j < r.count; ++j) r.statuses[j] = statuses[first + j];
  }
}

std::optional<std::pair<transport::lockstep::Rejection, std::string>> check_status_record(
    const transport::StatusRecord& r, const std::vector<std::uint16_t>& ids) {
  using transport::lockstep::Rejection;
  if (auto bad = check_record_block(r.block, r.count, ids.size(), kStatusRecordTurbines))
    return bad;
  const std::size_t first = static_cast<std::size_t>(r.block) * kStatusRecordTurbines;
  for (std::size_t j = 0; j < r.count; ++j) {
    const auto& s = r.statuses[j];
    if (s.turbine_id != ids[first + j])
      return std::pair{Rejection::kOutOfRange, "entry " + std::to_string(j) + " is not turbine " +
                                                   std::to_string(ids[first + j])};
    if (s.step != r.step)
      return std::pair{Rejection::kOutOfRange,
                       "entry " + std::to_string(j) + " is not of step " + std::to_string(r.step)};
    if (auto bad = transport::lockstep::check_status(s)) return bad;
  }
  return std::nullopt;
}

}  // namespace farm::transport::lockstep
