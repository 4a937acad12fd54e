#pragma once
// The plant's per-step records for the recorder (transport::PlantRecord, lock-step mode): step
// k's measurements, truths and applied commands of the whole farm in blocks of
// kPlantRecordTurbines turbines, farm order. One sample per block instead of three per turbine:
// at 10 turbines that is 2 datagrams instead of 30 a step (docs/protocol.md).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "transport/bus.h"
#include "transport/lockstep/step_inbox.h"

namespace farm::transport::lockstep {

// Blocks of a farm of n turbines: ceil(n / kPlantRecordTurbines).
std::size_t plant_record_blocks(std::size_t n);

// Step k's records (m, cmd, truth: one per turbine, farm order, all of step k) into `out`.
void pack_plant_records(std::int64_t k, const std::vector<transport::TurbineMeasurement>& m,
                        const std::vector<transport::TurbineCommand>& cmd,
                        const std::vector<transport::PlantTruth>& truth,
                        std::vector<transport::PlantRecord>& out);

// A record is filed whole or rejected whole, as one sample: this is why it is rejected (a block
// the farm does not have, a count that is not the block's size, an entry of another turbine or
// step, a non-finite measurement or command), for a farm whose turbine ids in farm order are
// `ids`. Its step and duplicates are checked where its entries are filed (StepInbox).
std::optional<std::pair<transport::lockstep::Rejection, std::string>> check_plant_record(
    const transport::PlantRecord& r, const std::vector<std::uint16_t>& ids);

}  // namespace farm::transport::lockstep
