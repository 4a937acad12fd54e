#pragma once
// What the recorder's two block records (PlantRecord, StatusRecord) share: a farm of n turbines
// in farm order is cut into blocks of per_block turbines (block b holds turbines
// per_block b .. per_block b + count - 1; the last block may be short), and a record's header
// (block, count) must fit the farm before its entries are looked at.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "transport/lockstep/step_inbox.h"

namespace farm::transport::lockstep {

// Blocks of a farm of n turbines: ceil(n / per_block).
inline std::size_t record_blocks(std::size_t n, std::size_t per_block) {
  return (n + per_block - 1) / per_block;
}

// Why a record's header does not fit a farm of n turbines (a block it does not have, a count
// that is not the block's size), or nothing.
inline std::optional<std::pair<transport::lockstep::Rejection, std::string>> check_record_block(
    std::uint16_t block, std::uint8_t count, std::size_t n, std::size_t per_block) {
  using transport::lockstep::Rejection;
  const std::size_t blocks = record_blocks(n, per_block);
  if (block >= blocks)
    return std::pair{Rejection::kUnknownTurbine,
                     "block " + std::to_string(block) + ", the farm has " + std::to_string(blocks)};
  const std::size_t size = std::min(per_block, n - static_cast<std::size_t>(block) * per_block);
  if (count != size)
    return std::pair{Rejection::kOutOfRange, "holds " + std::to_string(count) +
                                                 " turbines, its block " + std::to_string(size)};
  return std::nullopt;
}

}  // namespace farm::transport::lockstep
