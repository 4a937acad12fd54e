#pragma once
// Helpers for the transport tests: samples with every field set to a distinctive value, a
// bit-for-bit comparison, a DDS domain id of the test's own, and waits with generous deadlines
// (a deadline only turns a hang into a failure; no test asserts how long anything takes).
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "transport/bus.h"
#include "transport/domain_lease.h"

namespace farm::transport::testing {

inline constexpr std::chrono::seconds kGenerous{30};

// A publishing and a subscribing bus's vendors: the parameter of the vendor-pair suites.
struct Pair {
  Vendor publisher;
  Vendor subscriber;
};

// Every pair the suites run: each vendor alone, and both directions across vendors.
inline const std::vector<Pair> kVendorPairs = {{Vendor::kInProcess, Vendor::kInProcess},
                                               {Vendor::kFast, Vendor::kFast},
                                               {Vendor::kCyclone, Vendor::kCyclone},
                                               {Vendor::kFast, Vendor::kCyclone},
                                               {Vendor::kCyclone, Vendor::kFast}};

// "FastToCyclone": the test-name suffix of a pair.
inline std::string pair_name(const Pair& p) {
  auto cap = [](std::string_view v) {
    std::string s(v);
    s[0] = static_cast<char>(s[0] - 'a' + 'A');
    return s;
  };
  return cap(to_string(p.publisher)) + "To" + cap(to_string(p.subscriber));
}

inline DomainLease lease_domain() {
  return DomainLease::acquire(kTestDomainFirst, kTestDomainLast, ::getpid());
}

inline BusOptions options(Vendor vendor, int domain_id, const std::string& name) {
  BusOptions o;
  o.vendor = vendor;
  o.domain_id = domain_id;
  o.participant_name = name;
  return o;
}

// ---- values -----------------------------------------------------------------------------------

// Doubles whose bits are easy to lose on the way: signed zero, subnormal, extremes, infinities,
// a NaN with a payload, and values with all 52 mantissa bits in use.
inline double special(int k) {
  switch (k % 8) {
    case 0:
      return -0.0;
    case 1:
      return std::numeric_limits<double>::denorm_min();
    case 2:
      return std::numeric_limits<double>::max();
    case 3:
      return std::numeric_limits<double>::infinity();
    case 4:
      return -std::numeric_limits<double>::infinity();
    case 5:
      return std::bit_cast<double>(std::uint64_t{0x7ff8dead0000beefULL});  // NaN, payload
    case 6:
      return -std::numeric_limits<double>::min();
    default:
      return 1.0 / 3.0;
  }
}
// An ordinary value unique to (seed, field).
inline double value(int seed, int field) {
  return seed * 1000.0 + field + 1.0 / (field + 3.0);
}

inline std::string text(int seed, std::size_t length) {
  std::string s;
  for (std::size_t i = 0; i < length; ++i) {
    s.push_back(static_cast<char>('!' + (seed * 7 + static_cast<int>(i)) % 94));
  }
  return s;
}

// Every field set; `special_values` puts the awkward doubles in.
inline TurbineMeasurement measurement(int seed, bool special_values = false) {
  auto v = [&](int f) { return special_values ? special(seed + f) : value(seed, f); };
  return TurbineMeasurement{static_cast<std::uint16_t>(seed % 65535 + 1),
                            1000000007LL * seed,
                            v(1),
                            v(2),
                            v(3),
                            v(4),
                            v(5),
                            seed % 2 == 1};
}
inline TurbineCommand command(int seed, bool special_values = false) {
  auto v = [&](int f) { return special_values ? special(seed + f) : value(seed, f); };
  return TurbineCommand{static_cast<std::uint16_t>(seed % 65535 + 2), -3LL * seed - 1, v(1), v(2)};
}
inline TurbineStatus status(int seed, bool special_values = false) {
  auto v = [&](int f) { return special_values ? special(seed + f) : value(seed, f); };
  TurbineStatus s;
  s.turbine_id = static_cast<std::uint16_t>(seed % 65535 + 3);
  s.step = (std::int64_t{1} << 40) + seed;
  s.power_reference_w = v(1);
  s.demanded_power_w = v(2);
  s.u_w = v(3);
  s.power_w = v(4);
  s.thrust_estimate_n = v(5);
  s.wind_estimate_m_s = v(6);
  s.thrust_limit_n = v(7);
  s.mode = static_cast<std::uint8_t>(seed % 2 == 0 ? kModeThrustTracking : 0xa5);
  s.greedy = seed % 2 == 0;
  s.available_power_w = v(8);
  s.region = v(9);
  return s;
}
inline FarmReference reference(int seed, bool special_values = false) {
  auto v = [&](int f) { return special_values ? special(seed + f) : value(seed, f); };
  return FarmReference{
      static_cast<std::uint16_t>(65535 - seed % 65535),
      std::numeric_limits<std::int64_t>::max() - seed,
      std::numeric_limits<std::int64_t>::min() + seed,
      v(1),
      v(2),
      std::numeric_limits<std::uint32_t>::max() - static_cast<std::uint32_t>(seed)};
}
inline PlantTruth truth(int seed, bool special_values = false) {
  auto v = [&](int f) { return special_values ? special(seed + f) : value(seed, f); };
  return PlantTruth{static_cast<std::uint16_t>(seed % 65535 + 4),
                    7LL * seed,
                    v(1),
                    v(2),
                    v(3),
                    v(4),
                    v(5),
                    v(6),
                    v(7),
                    v(8),
                    v(9)};
}
inline TurbineTrim trim(int seed, bool special_values = false) {
  auto v = [&](int f) { return special_values ? special(seed + f) : value(seed, f); };
  return TurbineTrim{static_cast<std::uint16_t>(seed % 65535 + 6), -17LL * seed - 5, v(1), v(2),
                     v(3)};
}
inline FarmStatus farm_status(int seed, bool special_values = false) {
  auto v = [&](int f) { return special_values ? special(seed + f) : value(seed, f); };
  return FarmStatus{(std::int64_t{1} << 45) - seed, v(1), v(2), v(3)};
}
// Entries 0..count-1 are the per-topic generators' samples, seeds 6 seed + entry (distinct
// across records, so a swapped entry or record shows; their ids and steps are not the record's,
// which the wire does not care about); the entries from `count` on are zero, as bus.h requires.
// With special_values, the 12 entries of two consecutive seeds carry every awkward double in
// every field of every entry type.
inline PlantRecord plant_record(int seed, bool special_values = false,
                                std::size_t count = kPlantRecordTurbines) {
  PlantRecord r;
  r.block = static_cast<std::uint16_t>(65535 - seed % 65535);
  r.step = std::numeric_limits<std::int64_t>::min() / 3 + 23LL * seed;
  r.count = static_cast<std::uint8_t>(count);
  for (std::size_t j = 0; j < count; ++j) {
    const int s = 6 * seed + static_cast<int>(j);
    r.measurements[j] = measurement(s, special_values);
    r.commands[j] = command(s, special_values);
    r.truths[j] = truth(s, special_values);
  }
  return r;
}
// Entries 0..count-1 are status(12 seed + entry) (distinct across records); the entries from
// `count` on are zero. With special_values, every awkward double is in every field of a record.
inline StatusRecord status_record(int seed, bool special_values = false,
                                  std::size_t count = kStatusRecordTurbines) {
  StatusRecord r;
  r.block = static_cast<std::uint16_t>(65535 - seed % 65535);
  r.step = std::numeric_limits<std::int64_t>::max() / 5 - 29LL * seed;
  r.count = static_cast<std::uint8_t>(count);
  for (std::size_t j = 0; j < count; ++j)
    r.statuses[j] = status(12 * seed + static_cast<int>(j), special_values);
  return r;
}
inline Announce announce(int seed) {
  Announce a;
  a.role = seed % 3 == 0 ? Role::kRecorder : seed % 3 == 1 ? Role::kAgent : Role::kObserver;
  a.turbine_id = static_cast<std::uint16_t>(seed % 65535 + 5);
  a.step = -seed;
  a.state = seed % 2 == 0 ? ParticipantState::kFailed : ParticipantState::kReady;
  a.protocol_version = static_cast<std::uint16_t>(0xbeef + seed);
  a.vendor = text(seed, kMaxStringBytes);  // the longest the wire allows
  a.pid = 0xfffffff0u + static_cast<std::uint32_t>(seed % 15);
  a.run_id = "run \xc3\xa9\xe2\x82\xac " + std::to_string(seed);               // UTF-8
  a.scenario_hash = 0xfedcba9876543210ULL + static_cast<std::uint64_t>(seed);  // top bit set
  return a;
}
inline Start start(int seed) {
  return Start{text(seed + 1, kMaxStringBytes),
               11LL * seed,
               987654321LL + seed,
               static_cast<std::uint16_t>(65535 - seed % 7),
               50000000LL + seed,
               (std::int64_t{1} << 35) + 3 * seed,
               seed % 2 == 0,
               1797000000000000000LL + 7 * seed};
}
inline Stop stop(int seed) {
  return Stop{text(seed + 2, 1), 13LL * seed,
              seed % 2 == 0 ? StopReason::kTimeout : StopReason::kInterrupted,
              seed % 3 == 0 ? std::string() : "turbine 3 silent at step " + std::to_string(seed)};
}
// Every counter distinct and using its whole width; the role may be one this program does not
// know (another program's ROLE_*), which the wire carries unchanged.
inline ParticipantReport report(int seed) {
  const auto u32 = [&](std::uint32_t f) {
    return 0xfffff000u + 16u * f + static_cast<std::uint32_t>(seed % 16);
  };
  ParticipantReport p;
  p.role = seed % 3 == 0 ? Role::kObserver : seed % 3 == 1 ? Role::kAgent : static_cast<Role>(0xa5);
  p.turbine_id = static_cast<std::uint16_t>(seed % 65535 + 7);
  p.run_id = seed % 2 == 0 ? text(seed + 3, kMaxStringBytes) : std::string();
  p.step = std::numeric_limits<std::int64_t>::min() + 19LL * seed;
  p.rejected_non_finite = u32(1);
  p.rejected_out_of_range = u32(2);
  p.rejected_unknown_turbine = u32(3);
  p.rejected_past_step = u32(4);
  p.rejected_duplicate = u32(5);
  p.mode_switches = u32(6);
  p.controller_rejections = u32(7);
  p.solver_rhs_evaluations = 0x8000000000000001ULL + static_cast<std::uint64_t>(seed);
  p.solver_internal_steps = 0xffffffff00000000ULL + static_cast<std::uint64_t>(seed);
  p.late_inputs = u32(8);
  p.safe_mode_entries = u32(9);
  p.retakes = u32(10);
  return p;
}

// ---- bit-for-bit comparison --------------------------------------------------------------------

inline std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

// Same bits (so NaN payloads and signed zeros count), and == for every non-NaN value.
inline void expect_same_double(double a, double b, const char* field) {
  EXPECT_EQ(bits(a), bits(b)) << field << ": " << a << " vs " << b;
  if (!std::isnan(a)) {
    EXPECT_TRUE(a == b) << field;
  }
}
#define FARM_EXPECT_SAME_DOUBLE(a, b, field) expect_same_double((a).field, (b).field, #field);
#define FARM_EXPECT_SAME(a, b, field) EXPECT_EQ((a).field, (b).field) << #field;

inline void expect_same(const TurbineMeasurement& a, const TurbineMeasurement& b) {
  FARM_EXPECT_SAME(a, b, turbine_id)
  FARM_EXPECT_SAME(a, b, step)
  FARM_EXPECT_SAME_DOUBLE(a, b, rotor_speed_rad_s)
  FARM_EXPECT_SAME_DOUBLE(a, b, generator_speed_rad_s)
  FARM_EXPECT_SAME_DOUBLE(a, b, generator_torque_n_m)
  FARM_EXPECT_SAME_DOUBLE(a, b, pitch_rad)
  FARM_EXPECT_SAME_DOUBLE(a, b, electrical_power_w)
  FARM_EXPECT_SAME(a, b, local_control)
}
inline void expect_same(const TurbineCommand& a, const TurbineCommand& b) {
  FARM_EXPECT_SAME(a, b, turbine_id)
  FARM_EXPECT_SAME(a, b, step)
  FARM_EXPECT_SAME_DOUBLE(a, b, pitch_command_rad)
  FARM_EXPECT_SAME_DOUBLE(a, b, torque_command_n_m)
}
inline void expect_same(const TurbineStatus& a, const TurbineStatus& b) {
  FARM_EXPECT_SAME(a, b, turbine_id)
  FARM_EXPECT_SAME(a, b, step)
  FARM_EXPECT_SAME_DOUBLE(a, b, power_reference_w)
  FARM_EXPECT_SAME_DOUBLE(a, b, demanded_power_w)
  FARM_EXPECT_SAME_DOUBLE(a, b, u_w)
  FARM_EXPECT_SAME_DOUBLE(a, b, power_w)
  FARM_EXPECT_SAME_DOUBLE(a, b, thrust_estimate_n)
  FARM_EXPECT_SAME_DOUBLE(a, b, wind_estimate_m_s)
  FARM_EXPECT_SAME_DOUBLE(a, b, thrust_limit_n)
  FARM_EXPECT_SAME(a, b, mode)
  FARM_EXPECT_SAME(a, b, greedy)
  FARM_EXPECT_SAME_DOUBLE(a, b, available_power_w)
  FARM_EXPECT_SAME_DOUBLE(a, b, region)
}
inline void expect_same(const FarmReference& a, const FarmReference& b) {
  FARM_EXPECT_SAME(a, b, turbine_id)
  FARM_EXPECT_SAME(a, b, step)
  FARM_EXPECT_SAME(a, b, effective_step)
  FARM_EXPECT_SAME_DOUBLE(a, b, power_reference_w)
  FARM_EXPECT_SAME_DOUBLE(a, b, thrust_limit_n)
  FARM_EXPECT_SAME(a, b, hold_steps)
}
inline void expect_same(const PlantTruth& a, const PlantTruth& b) {
  FARM_EXPECT_SAME(a, b, turbine_id)
  FARM_EXPECT_SAME(a, b, step)
  FARM_EXPECT_SAME_DOUBLE(a, b, wind_m_s)
  FARM_EXPECT_SAME_DOUBLE(a, b, thrust_n)
  FARM_EXPECT_SAME_DOUBLE(a, b, tower_base_moment_n_m)
  FARM_EXPECT_SAME_DOUBLE(a, b, aero_torque_n_m)
  FARM_EXPECT_SAME_DOUBLE(a, b, tower_top_displacement_m)
  FARM_EXPECT_SAME_DOUBLE(a, b, tower_top_velocity_m_s)
  FARM_EXPECT_SAME_DOUBLE(a, b, tip_speed_ratio)
  FARM_EXPECT_SAME_DOUBLE(a, b, power_coefficient)
  FARM_EXPECT_SAME_DOUBLE(a, b, thrust_coefficient)
}
inline void expect_same(const TurbineTrim& a, const TurbineTrim& b) {
  FARM_EXPECT_SAME(a, b, turbine_id)
  FARM_EXPECT_SAME(a, b, step)
  FARM_EXPECT_SAME_DOUBLE(a, b, wind_m_s)
  FARM_EXPECT_SAME_DOUBLE(a, b, u_w)
  FARM_EXPECT_SAME_DOUBLE(a, b, demanded_power_w)
}
inline void expect_same(const FarmStatus& a, const FarmStatus& b) {
  FARM_EXPECT_SAME(a, b, step)
  FARM_EXPECT_SAME_DOUBLE(a, b, demand_w)
  FARM_EXPECT_SAME_DOUBLE(a, b, redistributed_w)
  FARM_EXPECT_SAME_DOUBLE(a, b, available_at_start_w)
}
inline void expect_same(const PlantRecord& a, const PlantRecord& b) {
  FARM_EXPECT_SAME(a, b, block)
  FARM_EXPECT_SAME(a, b, step)
  FARM_EXPECT_SAME(a, b, count)
  for (std::size_t j = 0; j < kPlantRecordTurbines; ++j) {
    SCOPED_TRACE("entry " + std::to_string(j));
    expect_same(a.measurements[j], b.measurements[j]);
    expect_same(a.commands[j], b.commands[j]);
    expect_same(a.truths[j], b.truths[j]);
  }
}
// The entries from `count` on are zero, bit for bit (a -0.0 is not zero).
inline void expect_unused_entries_zero(const PlantRecord& r) {
  for (std::size_t j = r.count; j < kPlantRecordTurbines; ++j) {
    SCOPED_TRACE("unused entry " + std::to_string(j) + " of block " + std::to_string(r.block));
    expect_same(r.measurements[j], TurbineMeasurement{});
    expect_same(r.commands[j], TurbineCommand{});
    expect_same(r.truths[j], PlantTruth{});
  }
}
inline void expect_same(const StatusRecord& a, const StatusRecord& b) {
  FARM_EXPECT_SAME(a, b, block)
  FARM_EXPECT_SAME(a, b, step)
  FARM_EXPECT_SAME(a, b, count)
  for (std::size_t j = 0; j < kStatusRecordTurbines; ++j) {
    SCOPED_TRACE("entry " + std::to_string(j));
    expect_same(a.statuses[j], b.statuses[j]);
  }
}
inline void expect_unused_entries_zero(const StatusRecord& r) {
  for (std::size_t j = r.count; j < kStatusRecordTurbines; ++j) {
    SCOPED_TRACE("unused entry " + std::to_string(j) + " of block " + std::to_string(r.block));
    expect_same(r.statuses[j], TurbineStatus{});
  }
}
inline void expect_same(const Announce& a, const Announce& b) {
  FARM_EXPECT_SAME(a, b, role)
  FARM_EXPECT_SAME(a, b, turbine_id)
  FARM_EXPECT_SAME(a, b, step)
  FARM_EXPECT_SAME(a, b, state)
  FARM_EXPECT_SAME(a, b, protocol_version)
  FARM_EXPECT_SAME(a, b, vendor)
  FARM_EXPECT_SAME(a, b, pid)
  FARM_EXPECT_SAME(a, b, run_id)
  FARM_EXPECT_SAME(a, b, scenario_hash)
}
inline void expect_same(const Start& a, const Start& b) {
  FARM_EXPECT_SAME(a, b, run_id)
  FARM_EXPECT_SAME(a, b, step)
  FARM_EXPECT_SAME(a, b, n_steps)
  FARM_EXPECT_SAME(a, b, n_turbines)
  FARM_EXPECT_SAME(a, b, dt_ns)
  FARM_EXPECT_SAME(a, b, reference_period_steps)
  FARM_EXPECT_SAME(a, b, real_time)
  FARM_EXPECT_SAME(a, b, start_wall_ns)
}
inline void expect_same(const Stop& a, const Stop& b) {
  FARM_EXPECT_SAME(a, b, run_id)
  FARM_EXPECT_SAME(a, b, step)
  FARM_EXPECT_SAME(a, b, reason_code)
  FARM_EXPECT_SAME(a, b, reason)
}
inline void expect_same(const ParticipantReport& a, const ParticipantReport& b) {
  FARM_EXPECT_SAME(a, b, role)
  FARM_EXPECT_SAME(a, b, turbine_id)
  FARM_EXPECT_SAME(a, b, run_id)
  FARM_EXPECT_SAME(a, b, step)
  FARM_EXPECT_SAME(a, b, rejected_non_finite)
  FARM_EXPECT_SAME(a, b, rejected_out_of_range)
  FARM_EXPECT_SAME(a, b, rejected_unknown_turbine)
  FARM_EXPECT_SAME(a, b, rejected_past_step)
  FARM_EXPECT_SAME(a, b, rejected_duplicate)
  FARM_EXPECT_SAME(a, b, mode_switches)
  FARM_EXPECT_SAME(a, b, controller_rejections)
  FARM_EXPECT_SAME(a, b, solver_rhs_evaluations)
  FARM_EXPECT_SAME(a, b, solver_internal_steps)
  FARM_EXPECT_SAME(a, b, late_inputs)
  FARM_EXPECT_SAME(a, b, safe_mode_entries)
  FARM_EXPECT_SAME(a, b, retakes)
}

// Field by field, bit for bit (expect_same), and with the struct's operator== (every field,
// including one a later change adds to bus.h but not to expect_same). operator== cannot hold for
// a sample with a NaN, so it is checked on the samples equal to themselves: every sample made
// with ordinary values.
template <class T>
void expect_same_sequence(const std::vector<T>& got, const std::vector<T>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    SCOPED_TRACE("sample " + std::to_string(i));
    expect_same(got[i], want[i]);
    const T copy = want[i];
    if (copy == want[i]) {
      EXPECT_TRUE(got[i] == want[i]) << "operator== (every field)";
    }
  }
}

// ---- waiting ----------------------------------------------------------------------------------

// Polls a discovery condition (discovery has no event in the Bus API) until it holds or the
// deadline passes.
inline bool eventually(const std::function<bool()>& condition,
                       std::chrono::steady_clock::duration deadline = kGenerous) {
  const auto end = std::chrono::steady_clock::now() + deadline;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// Everything a bus received on the topics it subscribed to, in arrival order.
struct Received {
  std::vector<Topic> topics;  // the subscribed topics, taken on every round
  std::vector<TurbineMeasurement> measurements;
  std::vector<TurbineCommand> commands;
  std::vector<TurbineStatus> statuses;
  std::vector<FarmReference> references;
  std::vector<PlantTruth> truths;
  std::vector<TurbineTrim> trims;
  std::vector<FarmStatus> farm_statuses;
  std::vector<PlantRecord> plant_records;
  std::vector<StatusRecord> status_records;
  std::vector<Announce> announces;
  std::vector<Start> starts;
  std::vector<Stop> stops;
  std::vector<ParticipantReport> reports;

  std::size_t total() const {
    return measurements.size() + commands.size() + statuses.size() + references.size() +
           truths.size() + trims.size() + farm_statuses.size() + plant_records.size() +
           status_records.size() + announces.size() + starts.size() + stops.size() + reports.size();
  }
  void take_from(Bus& bus) {
    for (Topic t : topics) {
      switch (t) {
        case Topic::kTurbineMeasurement:
          bus.take_into(measurements);
          break;
        case Topic::kTurbineCommand:
          bus.take_into(commands);
          break;
        case Topic::kTurbineStatus:
          bus.take_into(statuses);
          break;
        case Topic::kFarmReference:
          bus.take_into(references);
          break;
        case Topic::kPlantTruth:
          bus.take_into(truths);
          break;
        case Topic::kTurbineTrim:
          bus.take_into(trims);
          break;
        case Topic::kFarmStatus:
          bus.take_into(farm_statuses);
          break;
        case Topic::kPlantRecord:
          bus.take_into(plant_records);
          break;
        case Topic::kStatusRecord:
          bus.take_into(status_records);
          break;
        case Topic::kAnnounce:
          bus.take_into(announces);
          break;
        case Topic::kStart:
          bus.take_into(starts);
          break;
        case Topic::kStop:
          bus.take_into(stops);
          break;
        case Topic::kParticipantReport:
          bus.take_into(reports);
          break;
      }
    }
  }
};

// Subscribes `bus` to `topics` and returns the (empty) record of what it receives.
inline Received subscribe(Bus& bus, std::vector<Topic> topics) {
  for (Topic t : topics) bus.subscribe(t);
  Received r;
  r.topics = std::move(topics);
  return r;
}

// Takes everything `bus` receives into `r`, blocking in Bus::wait between rounds, until `done`
// holds or the deadline passes. Returns done().
inline bool receive_until(Bus& bus, Received& r, const std::function<bool()>& done,
                          std::chrono::steady_clock::duration deadline = kGenerous) {
  const auto end = std::chrono::steady_clock::now() + deadline;
  r.take_from(bus);
  while (!done()) {
    const auto left = end - std::chrono::steady_clock::now();
    if (left <= std::chrono::steady_clock::duration::zero()) return false;
    bus.wait(left);
    r.take_from(bus);
  }
  return true;
}

}  // namespace farm::transport::testing
