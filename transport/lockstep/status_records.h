#pragma once
// The farm controller's per-step records of the agents' statuses for the recorder
// (transport::StatusRecord, lock-step mode): step k's TurbineStatus of the whole farm in blocks of
// kStatusRecordTurbines turbines, farm order. The farm controller reads every status anyway; the
// recorder reading them too made each agent send its status twice a step. At 100 turbines that is
// 9 datagrams a step instead of 100 (docs/protocol.md).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "transport/bus.h"
#include "transport/lockstep/step_inbox.h"

namespace farm::transport::lockstep {

// Blocks of a farm of n turbines: ceil(n / kStatusRecordTurbines).
std::size_t status_record_blocks(std::size_t n);

// Step k's statuses (one per turbine, farm order, all of step k) into `out`.
void pack_status_records(std::int64_t k, const std::vector<transport::TurbineStatus>& statuses,
                         std::vector<transport::StatusRecord>& out);

// A record is filed whole or rejected whole, as one sample: this is why it is rejected (a block
// the farm does not have, a count that is not the block's size, an entry of another turbine or
// step, an entry that check_status refuses), for a farm whose turbine ids in farm order are
// `ids`. Its step and duplicates are checked where its entries are filed (StepInbox).
std::optional<std::pair<transport::lockstep::Rejection, std::string>> check_status_record(
    const transport::StatusRecord& r, const std::vector<std::uint16_t>& ids);

}  // namespace farm::transport::lockstep
