// The farm controller's records of the agents' statuses for the recorder
// (transport/lockstep/status_records.h): a farm's step packs into blocks of twelve turbines in
// farm order and back without a bit changed, and a record that is malformed in any one way is
// rejected whole, with the rejection the bus counts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "transport/lockstep/status_records.h"

using namespace farm;
using transport::kStatusRecordTurbines;
using transport::lockstep::Rejection;

namespace {

struct Step {
  std::vector<std::uint16_t> ids;
  std::vector<transport::TurbineStatus> statuses;
};

// A step of n turbines numbered 11, 12, ... (ids that are not indices), every value distinct.
Step farm_step(std::size_t n, std::int64_t k) {
  Step s;
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = static_cast<std::uint16_t>(11 + i);
    const double x = static_cast<double>(i) + 0.125;
    s.ids.push_back(id);
    transport::TurbineStatus t;
    t.turbine_id = id;
    t.step = k;
    t.power_reference_w = 5e6 * x;
    t.demanded_power_w = 4e6 * x;
    t.u_w = 1e6 * x;
    t.power_w = 3.9e6 * x;
    t.thrust_estimate_n = 6e5 * x;
    t.wind_estimate_m_s = 9 + x;
    // No limit on even turbines: +infinity is a valid thrust limit and must be carried.
    t.thrust_limit_n = i % 2 == 0 ? std::numeric_limits<double>::infinity() : 7e5 * x;
    t.mode = static_cast<std::uint8_t>(i % 2);
    t.greedy = i % 3 == 0;
    t.available_power_w = 6e6 * x;
    t.region = 2.5;
    s.statuses.push_back(t);
  }
  return s;
}

}  // namespace

TEST(StatusRecords, ABlockHoldsTwelveTurbines) {
  EXPECT_EQ(kStatusRecordTurbines, 12u);
  EXPECT_EQ(transport::lockstep::status_record_blocks(1), 1u);
  EXPECT_EQ(transport::lockstep::status_record_blocks(12), 1u);
  EXPECT_EQ(transport::lockstep::status_record_blocks(13), 2u);
  EXPECT_EQ(transport::lockstep::status_record_blocks(100), 9u);
}

TEST(StatusRecords, PackKeepsFarmOrderAndEveryValue) {
  const auto s = farm_step(25, 42);
  std::vector<transport::StatusRecord> records;
  transport::lockstep::pack_status_records(42, s.statuses, records);
  ASSERT_EQ(records.size(), 3u);
  std::size_t i = 0;
  for (std::size_t b = 0; b < records.size(); ++b) {
    const auto& r = records[b];
    EXPECT_EQ(r.block, b);
    EXPECT_EQ(r.step, 42);
    EXPECT_EQ(r.count, b < 2 ? 12 : 1);
    EXPECT_FALSE(transport::lockstep::check_status_record(r, s.ids)) << "block " << b;
    for (std::size_t j = 0; j < kStatusRecordTurbines; ++j) {
      if (j < r.count) {
        EXPECT_EQ(r.statuses[j], s.statuses[i]);
        ++i;
      } else {  // unused entries are zero
        EXPECT_EQ(r.statuses[j], transport::TurbineStatus{});
      }
    }
  }
  EXPECT_EQ(i, 25u);
  // Packing again reuses the vector: a smaller farm leaves no block of the larger one behind.
  transport::lockstep::pack_status_records(43, farm_step(3, 43).statuses, records);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].count, 3);
  EXPECT_EQ(records[0].statuses[3], transport::TurbineStatus{});
}

TEST(StatusRecords, AMalformedRecordIsRejectedWithItsReason) {
  const auto s = farm_step(20, 5);
  std::vector<transport::StatusRecord> records;
  transport::lockstep::pack_status_records(5, s.statuses, records);
  ASSERT_EQ(records.size(), 2u);
  auto expect = [&](transport::StatusRecord r, Rejection why, const char* what,
                    const std::vector<std::uint16_t>* ids = nullptr) {
    const auto bad = transport::lockstep::check_status_record(r, ids ? *ids : s.ids);
    ASSERT_TRUE(bad) << what;
    EXPECT_EQ(bad->first, why) << what << ": " << bad->second;
    EXPECT_FALSE(bad->second.empty());
  };
  auto r = records[0];
  r.block = 2;
  expect(r, Rejection::kUnknownTurbine, "a block the farm does not have");
  r = records[1];
  r.count = 9;
  expect(r, Rejection::kOutOfRange, "more turbines than the last block has");
  r = records[0];
  r.count = 11;
  expect(r, Rejection::kOutOfRange, "fewer turbines than a full block");
  r = records[0];
  std::swap(r.statuses[1], r.statuses[2]);
  expect(r, Rejection::kOutOfRange, "entries out of farm order");
  r = records[1];
  r.statuses[4].step = 4;
  expect(r, Rejection::kOutOfRange, "an entry of another step");
  r = records[0];
  r.statuses[3].power_w = std::numeric_limits<double>::quiet_NaN();
  expect(r, Rejection::kNonFinite, "a NaN power");
  r = records[1];
  r.statuses[0].thrust_estimate_n = -std::numeric_limits<double>::infinity();
  expect(r, Rejection::kNonFinite, "an infinite thrust estimate");
  r = records[1];
  r.statuses[7].thrust_limit_n = std::numeric_limits<double>::quiet_NaN();
  expect(r, Rejection::kNonFinite, "a NaN thrust limit");
  // The same records are good for their own farm, and not for a farm of other turbines.
  EXPECT_FALSE(transport::lockstep::check_status_record(records[1], s.ids));
  auto other = s.ids;
  other[19] = 99;
  expect(records[1], Rejection::kOutOfRange, "another farm's turbine", &other);
}
