// The plant's records for the recorder (transport/lockstep/plant_records.h): a farm's step packs
// into blocks of six turbines in farm order and back without a bit changed, and a record that
// is malformed in any one way is rejected whole, with the rejection the bus counts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "transport/lockstep/plant_records.h"

using namespace farm;
using transport::kPlantRecordTurbines;
using transport::lockstep::Rejection;

namespace {

struct Step {
  std::vector<std::uint16_t> ids;
  std::vector<transport::TurbineMeasurement> m;
  std::vector<transport::TurbineCommand> cmd;
  std::vector<transport::PlantTruth> truth;
};

// A step of n turbines numbered 11, 12, ... (ids that are not indices), every value distinct.
Step farm_step(std::size_t n, std::int64_t k) {
  Step s;
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = static_cast<std::uint16_t>(11 + i);
    const double x = static_cast<double>(i) + 0.125;
    s.ids.push_back(id);
    s.m.push_back({id, k, x, 97 * x, 1e6 * x, 0.01 * x, 2e6 * x, i % 2 == 1});
    s.cmd.push_back({id, k, 0.02 * x, 3e6 * x});
    transport::PlantTruth t;
    t.turbine_id = id;
    t.step = k;
    t.wind_m_s = 9 + x;
    t.thrust_n = 4e5 * x;
    t.tower_base_moment_n_m = 5e7 * x;
    t.tip_speed_ratio = std::numeric_limits<double>::infinity();  // carried, not judged
    s.truth.push_back(t);
  }
  return s;
}

}  // namespace

TEST(PlantRecords, ABlockHoldsSixTurbines) {
  EXPECT_EQ(kPlantRecordTurbines, 6u);
  EXPECT_EQ(transport::lockstep::plant_record_blocks(1), 1u);
  EXPECT_EQ(transport::lockstep::plant_record_blocks(6), 1u);
  EXPECT_EQ(transport::lockstep::plant_record_blocks(7), 2u);
  EXPECT_EQ(transport::lockstep::plant_record_blocks(100), 17u);
}

TEST(PlantRecords, PackKeepsFarmOrderAndEveryValue) {
  const auto s = farm_step(13, 42);
  std::vector<transport::PlantRecord> records;
  transport::lockstep::pack_plant_records(42, s.m, s.cmd, s.truth, records);
  ASSERT_EQ(records.size(), 3u);
  std::size_t i = 0;
  for (std::size_t b = 0; b < records.size(); ++b) {
    const auto& r = records[b];
    EXPECT_EQ(r.block, b);
    EXPECT_EQ(r.step, 42);
    EXPECT_EQ(r.count, b < 2 ? 6 : 1);
    EXPECT_FALSE(transport::lockstep::check_plant_record(r, s.ids)) << "block " << b;
    for (std::size_t j = 0; j < kPlantRecordTurbines; ++j) {
      if (j < r.count) {
        EXPECT_EQ(r.measurements[j], s.m[i]);
        EXPECT_EQ(r.commands[j], s.cmd[i]);
        EXPECT_EQ(r.truths[j], s.truth[i]);
        ++i;
      } else {  // unused entries are zero
        EXPECT_EQ(r.measurements[j], transport::TurbineMeasurement{});
        EXPECT_EQ(r.commands[j], transport::TurbineCommand{});
        EXPECT_EQ(r.truths[j], transport::PlantTruth{});
      }
    }
  }
  EXPECT_EQ(i, 13u);
}

TEST(PlantRecords, AMalformedRecordIsRejectedWithItsReason) {
  const auto s = farm_step(8, 5);
  std::vector<transport::PlantRecord> records;
  transport::lockstep::pack_plant_records(5, s.m, s.cmd, s.truth, records);
  ASSERT_EQ(records.size(), 2u);
  auto expect = [&](transport::PlantRecord r, Rejection why, const char* what,
                    const std::vector<std::uint16_t>* ids = nullptr) {
    const auto bad = transport::lockstep::check_plant_record(r, ids ? *ids : s.ids);
    ASSERT_TRUE(bad) << what;
    EXPECT_EQ(bad->first, why) << what << ": " << bad->second;
    EXPECT_FALSE(bad->second.empty());
  };
  auto r = records[0];
  r.block = 2;
  expect(r, Rejection::kUnknownTurbine, "a block the farm does not have");
  r = records[1];
  r.count = 6;
  expect(r, Rejection::kOutOfRange, "more turbines than the last block has");
  r = records[0];
  r.count = 5;
  expect(r, Rejection::kOutOfRange, "fewer turbines than a full block");
  r = records[0];
  std::swap(r.commands[1], r.commands[2]);
  expect(r, Rejection::kOutOfRange, "entries out of farm order");
  r = records[1];
  r.truths[1].step = 4;
  expect(r, Rejection::kOutOfRange, "an entry of another step");
  r = records[0];
  r.measurements[3].generator_speed_rad_s = std::numeric_limits<double>::quiet_NaN();
  expect(r, Rejection::kNonFinite, "a NaN measurement");
  r = records[1];
  r.commands[0].torque_command_n_m = -std::numeric_limits<double>::infinity();
  expect(r, Rejection::kNonFinite, "an infinite command");
  // The same records are good for their own farm, and not for a farm of other turbines.
  EXPECT_FALSE(transport::lockstep::check_plant_record(records[1], s.ids));
  auto other = s.ids;
  other[7] = 99;
  expect(records[1], Rejection::kOutOfRange, "another farm's turbine", &other);
}
