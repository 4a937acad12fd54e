// libFuzzer target: a bus sample from the network, as each participant receives it.
//
// Input: byte 0 picks the vendor (bit 0: Fast DDS or Cyclone DDS) and the topic (the rest, modulo
// the topics below); the other bytes are the serialized payload as it travels, the 4-byte
// encapsulation header first, through that vendor's own receive-side deserializer
// (bus_sample_vendors.h: Fast DDS's generated PubSubType::deserialize, Cyclone DDS's
// dds_stream_normalize_data and dds_stream_read with the generated descriptor's ops).
// A sample either refuses to deserialize or becomes the plain struct (from_wire, as the
// adapters' receive paths do), which then meets the checks of the participants that read it: the
// validators (check_measurement, check_command, check_reference, check_status) and the record
// checks (check_plant_record, check_status_record) of transport/lockstep, then a StepInbox as
// the agents, the plant and the recorder keep them (the records' entries filed one by one, as
// the recorder files them). A crash, a sanitizer report, an exception or a broken contract of a
// check (it accepted a non-finite value it is documented to refuse) is a finding.
//
// FARM_FUZZ_WRITE_SEEDS=DIR (environment) writes a well-formed sample of every (vendor, topic)
// to DIR first: the seed corpus of fuzz/corpus/bus_sample/.
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "fuzz/bus_sample_vendors.h"
#include "transport/bus.h"
#include "transport/lockstep/plant_records.h"
#include "transport/lockstep/status_records.h"
#include "transport/lockstep/step_inbox.h"

namespace {

using namespace farm::transport;
namespace ls = farm::transport::lockstep;

// The farm the participants expect: 8 turbines (two PlantRecord blocks, one StatusRecord block).
const std::vector<std::uint16_t> kIds = {1, 2, 3, 4, 5, 6, 7, 8};

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz: FINDING: %s\n", what.c_str());
  std::abort();
}

template <class T>
std::optional<T> deserialize(bool cyclone, const std::uint8_t* data, std::size_t size) {
  return cyclone ? farm::fuzz::cyclone_deserialize<T>(data, size)
                 : farm::fuzz::fast_deserialize<T>(data, size);
}

bool finite_all(std::initializer_list<double> values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

// What each check promises of a sample it accepts (step_inbox.h, plant_records.h, ...).
void expect_accepted(const TurbineMeasurement& m) {
  if (!finite_all({m.rotor_speed_rad_s, m.generator_speed_rad_s, m.generator_torque_n_m,
                   m.pitch_rad, m.electrical_power_w}))
    finding("check_measurement accepted a non-finite measurement");
}
void expect_accepted(const TurbineCommand& c) {
  if (!finite_all({c.pitch_command_rad, c.torque_command_n_m}))
    finding("check_command accepted a non-finite command");
}
void expect_accepted(const FarmReference& r) {
  if (!std::isfinite(r.power_reference_w) || r.power_reference_w < 0 ||
      std::isnan(r.thrust_limit_n) || r.thrust_limit_n <= 0 || r.hold_steps < 1)
    finding("check_reference accepted a reference out of its range");
}
void expect_accepted(const TurbineStatus& s) {
  if (!finite_all({s.power_reference_w, s.demanded_power_w, s.u_w, s.power_w, s.thrust_estimate_n,
                   s.wind_estimate_m_s, s.available_power_w, s.region}) ||
      std::isnan(s.thrust_limit_n))
    finding("check_status accepted a non-finite status");
}

// A per-turbine sample: its check, then the inboxes of a participant that expects every turbine
// (the recorder, the plant) and of one that expects one (an agent), each handing out its next
// step when that completes, as a participant does.
template <class T>
void offer(const T& s, ls::Validator<T> check) {
  if (!check(s)) expect_accepted(s);
  ls::RejectionCounts counts;
  ls::StepInbox<T> all("fuzz", kIds, kIds, check, counts);
  ls::StepInbox<T> one("fuzz", {3}, kIds, check, counts);
  for (auto* inbox : {&all, &one}) {
    inbox->offer(s);
    inbox->offer(s);  // the same sample again: a duplicate unless it was refused
    // A participant takes the step it waits for (the run's next), never a sample's own step.
    const std::int64_t next = inbox->next_step();
    (void)inbox->missing(next);
    if (inbox->complete(next)) (void)inbox->take(next);
    (void)inbox->has(ls::step_of(s), s.turbine_id);
  }
}

void receive(const TurbineMeasurement& m) {
  offer<TurbineMeasurement>(m, ls::check_measurement);
}
void receive(const TurbineCommand& c) {
  offer<TurbineCommand>(c, ls::check_command);
}
void receive(const FarmReference& r) {
  offer<FarmReference>(r, ls::check_reference);
}
void receive(const TurbineStatus& s) {
  offer<TurbineStatus>(s, ls::check_status);
}
// A record is filed whole or not at all: its entries are offered only if the record passes.
void receive(const PlantRecord& r) {
  if (ls::check_plant_record(r, kIds)) return;
  for (std::size_t j = 0; j < r.count; ++j) {
    if (j >= r.measurements.size()) finding("check_plant_record accepted a count past the array");
    receive(r.measurements[j]);
    receive(r.commands[j]);
  }
}
void receive(const StatusRecord& r) {
  if (ls::check_status_record(r, kIds)) return;
  for (std::size_t j = 0; j < r.count; ++j) {
    if (j >= r.statuses.size()) finding("check_status_record accepted a count past the array");
    receive(r.statuses[j]);
  }
}
// The roster's announcements carry strings: they must arrive within their bound.
void receive(const Announce& a) {
  if (a.vendor.size() > 64 || a.run_id.size() > 64)
    finding("an Announce string past its bound of 64 bytes was deserialized");
}

template <class T>
void run(bool cyclone, const std::uint8_t* data, std::size_t size) {
  if (auto s = deserialize<T>(cyclone, data, size)) receive(*s);
}

constexpr int kTopics = 7;

void run_topic(int topic, bool cyclone, const std::uint8_t* data, std::size_t size) {
  switch (topic) {
    case 0:
      return run<TurbineMeasurement>(cyclone, data, size);
    case 1:
      return run<TurbineCommand>(cyclone, data, size);
    case 2:
      return run<FarmReference>(cyclone, data, size);
    case 3:
      return run<TurbineStatus>(cyclone, data, size);
    case 4:
      return run<PlantRecord>(cyclone, data, size);
    case 5:
      return run<StatusRecord>(cyclone, data, size);
    default:
      return run<Announce>(cyclone, data, size);
  }
}

template <class T>
void write_seed(const std::string& dir, int topic, const char* name, const T& s) {
  for (bool cyclone : {false, true}) {
    std::vector<std::uint8_t> bytes =
        cyclone ? farm::fuzz::cyclone_serialize(s) : farm::fuzz::fast_serialize(s);
    if (bytes.empty()) finding("a seed did not serialize");
    // Each vendor reads its own bytes back to the same sample (both vendors' bytes are the same).
    for (bool reader : {false, true})
      if (deserialize<T>(reader, bytes.data(), bytes.size()) != std::optional<T>(s))
        finding(std::string("a seed does not read back: ") + name);
    bytes.insert(bytes.begin(), static_cast<std::uint8_t>(topic * 2 + (cyclone ? 1 : 0)));
    std::ofstream f(dir + "/" + name + (cyclone ? "_cyclone" : "_fast"), std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  }
}

void write_seeds(const std::string& dir) {
  TurbineMeasurement m;
  m.turbine_id = 3;
  m.step = 7;
  m.rotor_speed_rad_s = 1.2;
  m.generator_speed_rad_s = 116;
  m.generator_torque_n_m = 4.1e4;
  m.pitch_rad = 0.05;
  m.electrical_power_w = 5e6;
  write_seed(dir, 0, "measurement", m);
  TurbineCommand c;
  c.turbine_id = 3;
  c.step = 7;
  c.pitch_command_rad = 0.05;
  c.torque_command_n_m = 4.1e4;
  write_seed(dir, 1, "command", c);
  FarmReference r;
  r.turbine_id = 3;
  r.effective_step = 7;
  r.power_reference_w = 4e6;
  r.thrust_limit_n = 4.5e5;
  r.hold_steps = 1;
  write_seed(dir, 2, "reference", r);
  TurbineStatus s;
  s.turbine_id = 3;
  s.step = 7;
  s.power_w = 4e6;
  s.thrust_limit_n = 4.5e5;
  write_seed(dir, 3, "status", s);
  PlantRecord p;
  p.block = 1;
  p.step = 7;
  p.count = 2;
  for (std::uint16_t j = 0; j < 2; ++j) {
    p.measurements[j] = m;
    p.measurements[j].turbine_id = static_cast<std::uint16_t>(7 + j);
    p.commands[j] = c;
    p.commands[j].turbine_id = static_cast<std::uint16_t>(7 + j);
    p.truths[j].turbine_id = static_cast<std::uint16_t>(7 + j);
    p.truths[j].step = 7;
  }
  write_seed(dir, 4, "plant_record", p);
  StatusRecord sr;
  sr.step = 7;
  sr.count = 8;
  for (std::uint16_t j = 0; j < 8; ++j) {
    sr.statuses[j] = s;
    sr.statuses[j].turbine_id = static_cast<std::uint16_t>(j + 1);
  }
  write_seed(dir, 5, "status_record", sr);
  Announce a;
  a.role = Role::kAgent;
  a.turbine_id = 3;
  a.state = ParticipantState::kReady;
  a.vendor = "cyclone";
  a.run_id = "fuzz";
  write_seed(dir, 6, "announce", a);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  if (const char* dir = std::getenv("FARM_FUZZ_WRITE_SEEDS")) write_seeds(dir);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const bool cyclone = (data[0] & 1) != 0;
  const int topic = (data[0] >> 1) % kTopics;
  run_topic(topic, cyclone, data + 1, size - 1);
  return 0;
}
