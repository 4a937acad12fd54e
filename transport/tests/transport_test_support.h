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
#include <type_traits>
#include <vector>

#include "transport/bus.h"
#include "transport/domain_lease.h"
#include "transport/message_text.h"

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
inline void expect_same_double(double a, double b, const std::string& field) {
  EXPECT_EQ(bits(a), bits(b)) << field << ": " << a << " vs " << b;
  if (!std::isnan(a)) {
    EXPECT_TRUE(a == b) << field;
  }
}

// Every field of a sample, at any depth, through the field list generated from farm.idl
// (Schema<T>::fields): doubles bit for bit, arrays entry by entry, nested samples field by
// field, the rest with ==. A field added to the IDL is compared with no edit here.
template <class M>
void expect_same_value(const M& a, const M& b, const std::string& path) {
  if constexpr (std::is_floating_point_v<M>) {
    expect_same_double(a, b, path);
  } else if constexpr (is_message<M>) {
    for_each_field<M>([&](const auto& field) {
      expect_same_value(a.*(field.member), b.*(field.member), path + "." + std::string(field.name));
    });
  } else if constexpr (requires { std::tuple_size<M>::value; }) {
    for (std::size_t j = 0; j < a.size(); ++j)
      expect_same_value(a[j], b[j], path + "[" + std::to_string(j) + "]");
  } else {
    EXPECT_TRUE(a == b) << path;
  }
}
template <class T>
requires is_message<T>
void expect_same(const T& a, const T& b) {
  expect_same_value(a, b, std::string(Schema<T>::name));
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
inline void expect_unused_entries_zero(const StatusRecord& r) {
  for (std::size_t j = r.count; j < kStatusRecordTurbines; ++j) {
    SCOPED_TRACE("unused entry " + std::to_string(j) + " of block " + std::to_string(r.block));
    expect_same(r.statuses[j], TurbineStatus{});
  }
}
// Field by field, bit for bit (expect_same), and with the struct's operator==. operator== cannot
// hold for a sample with a NaN, so it is checked on the samples equal to themselves: every
// sample made with ordinary values.
template <class T>
void expect_same_sequence(const std::vector<T>& got, const std::vector<T>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    SCOPED_TRACE("sample " + std::to_string(i) + ", expected " + describe(want[i]));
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
