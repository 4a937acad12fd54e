// The Cyclone DDS 0.10 adapter (C API, types from idlc: C structs farm_<Struct>).
//
// The network configuration is generated from BusOptions (network.h) and passed to
// dds_create_domain(), so CYCLONEDDS_URI and configuration files do not change a run. One domain
// entity per domain id per process (a registry counts the buses using it); one participant per
// bus. Readers take inside the data-available listener, which only converts and queues.
#include <dds/dds.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "cyclone/farm.h"
#include "transport/detail/adapters.h"
#include "transport/detail/network.h"
#include "transport/detail/qos.h"
#include "transport/detail/queued_bus.h"

namespace farm::transport::detail {
namespace {

std::string rc_text(dds_return_t rc) {
  return dds_strretcode(rc);
}

// ---- domains: one per id and process, shared by every bus on it -------------------------------

class Domains {
 public:
  // `hint` ends the message if the domain cannot be created (what the configuration needs).
  static void acquire(int id, const std::string& config, const std::string& hint) {
    std::lock_guard lock(mutex());
    auto& domains = registry();
    if (auto it = domains.find(id); it != domains.end()) {
      if (it->second.config != config) {
        throw std::invalid_argument("Cyclone DDS: domain " + std::to_string(id) +
                                    " is already in use in this process with another network "
                                    "configuration");
      }
      ++it->second.users;
      return;
    }
    const dds_entity_t domain = dds_create_domain(static_cast<dds_domainid_t>(id), config.c_str());
    if (domain < 0) {
      throw std::runtime_error("Cyclone DDS: cannot create domain " + std::to_string(id) + " (" +
                               rc_text(domain) + ")" + hint);
    }
    domains.emplace(id, Entry{domain, 1, config});
  }
  static void release(int id) noexcept {
    std::lock_guard lock(mutex());
    auto& domains = registry();
    auto it = domains.find(id);
    if (it == domains.end()) return;
    if (--it->second.users == 0) {
      dds_delete(it->second.domain);
      domains.erase(it);
    }
  }

 private:
  struct Entry {
    dds_entity_t domain;
    int users;
    std::string config;
  };
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static std::map<int, Entry>& registry() {
    static std::map<int, Entry> r;
    return r;
  }
};

// ---- plain <-> generated ----------------------------------------------------------------------

template <class T>
struct Wire;
template <>
struct Wire<TurbineMeasurement> {
  using Type = farm_TurbineMeasurement;
  static const dds_topic_descriptor_t* desc() { return &farm_TurbineMeasurement_desc; }
};
template <>
struct Wire<TurbineCommand> {
  using Type = farm_TurbineCommand;
  static const dds_topic_descriptor_t* desc() { return &farm_TurbineCommand_desc; }
};
template <>
struct Wire<TurbineStatus> {
  using Type = farm_TurbineStatus;
  static const dds_topic_descriptor_t* desc() { return &farm_TurbineStatus_desc; }
};
template <>
struct Wire<FarmReference> {
  using Type = farm_FarmReference;
  static const dds_topic_descriptor_t* desc() { return &farm_FarmReference_desc; }
};
template <>
struct Wire<PlantTruth> {
  using Type = farm_PlantTruth;
  static const dds_topic_descriptor_t* desc() { return &farm_PlantTruth_desc; }
};
template <>
struct Wire<TurbineTrim> {
  using Type = farm_TurbineTrim;
  static const dds_topic_descriptor_t* desc() { return &farm_TurbineTrim_desc; }
};
template <>
struct Wire<FarmStatus> {
  using Type = farm_FarmStatus;
  static const dds_topic_descriptor_t* desc() { return &farm_FarmStatus_desc; }
};
template <>
struct Wire<PlantRecord> {
  using Type = farm_PlantRecord;
  static const dds_topic_descriptor_t* desc() { return &farm_PlantRecord_desc; }
};
template <>
struct Wire<StatusRecord> {
  using Type = farm_StatusRecord;
  static const dds_topic_descriptor_t* desc() { return &farm_StatusRecord_desc; }
};
template <>
struct Wire<Announce> {
  using Type = farm_Announce;
  static const dds_topic_descriptor_t* desc() { return &farm_Announce_desc; }
};
template <>
struct Wire<Start> {
  using Type = farm_Start;
  static const dds_topic_descriptor_t* desc() { return &farm_Start_desc; }
};
template <>
struct Wire<Stop> {
  using Type = farm_Stop;
  static const dds_topic_descriptor_t* desc() { return &farm_Stop_desc; }
};
template <>
struct Wire<ParticipantReport> {
  using Type = farm_ParticipantReport;
  static const dds_topic_descriptor_t* desc() { return &farm_ParticipantReport_desc; }
};

// string<64> is char[65] in C. The value was validated (<= 64 bytes, no NUL).
template <std::size_t N>
void copy_string(const std::string& from, char (&to)[N]) {
  static_assert(N == kMaxStringBytes + 1);
  std::memcpy(to, from.data(), from.size());
  to[from.size()] = '\0';
}
template <std::size_t N>
std::string from_c_string(const char (&from)[N]) {
  return std::string(from, strnlen(from, N));
}

void to_wire(const TurbineMeasurement& s, farm_TurbineMeasurement& w) {
  w.turbine_id = s.turbine_id;
  w.step = s.step;
  w.rotor_speed_rad_s = s.rotor_speed_rad_s;
  w.generator_speed_rad_s = s.generator_speed_rad_s;
  w.generator_torque_n_m = s.generator_torque_n_m;
  w.pitch_rad = s.pitch_rad;
  w.electrical_power_w = s.electrical_power_w;
  w.local_control = s.local_control;
}
void from_wire(const farm_TurbineMeasurement& w, TurbineMeasurement& s) {
  s.turbine_id = w.turbine_id;
  s.step = w.step;
  s.rotor_speed_rad_s = w.rotor_speed_rad_s;
  s.generator_speed_rad_s = w.generator_speed_rad_s;
  s.generator_torque_n_m = w.generator_torque_n_m;
  s.pitch_rad = w.pitch_rad;
  s.electrical_power_w = w.electrical_power_w;
  s.local_control = w.local_control;
}

void to_wire(const TurbineCommand& s, farm_TurbineCommand& w) {
  w.turbine_id = s.turbine_id;
  w.step = s.step;
  w.pitch_command_rad = s.pitch_command_rad;
  w.torque_command_n_m = s.torque_command_n_m;
}
void from_wire(const farm_TurbineCommand& w, TurbineCommand& s) {
  s.turbine_id = w.turbine_id;
  s.step = w.step;
  s.pitch_command_rad = w.pitch_command_rad;
  s.torque_command_n_m = w.torque_command_n_m;
}

void to_wire(const TurbineStatus& s, farm_TurbineStatus& w) {
  w.turbine_id = s.turbine_id;
  w.step = s.step;
  w.power_reference_w = s.power_reference_w;
  w.demanded_power_w = s.demanded_power_w;
  w.u_w = s.u_w;
  w.power_w = s.power_w;
  w.thrust_estimate_n = s.thrust_estimate_n;
  w.wind_estimate_m_s = s.wind_estimate_m_s;
  w.thrust_limit_n = s.thrust_limit_n;
  w.mode = s.mode;
  w.greedy = s.greedy;
  w.available_power_w = s.available_power_w;
  w.region = s.region;
}
void from_wire(const farm_TurbineStatus& w, TurbineStatus& s) {
  s.turbine_id = w.turbine_id;
  s.step = w.step;
  s.power_reference_w = w.power_reference_w;
  s.demanded_power_w = w.demanded_power_w;
  s.u_w = w.u_w;
  s.power_w = w.power_w;
  s.thrust_estimate_n = w.thrust_estimate_n;
  s.wind_estimate_m_s = w.wind_estimate_m_s;
  s.thrust_limit_n = w.thrust_limit_n;
  s.mode = w.mode;
  s.greedy = w.greedy;
  s.available_power_w = w.available_power_w;
  s.region = w.region;
}

void to_wire(const FarmReference& s, farm_FarmReference& w) {
  w.turbine_id = s.turbine_id;
  w.step = s.step;
  w.effective_step = s.effective_step;
  w.power_reference_w = s.power_reference_w;
  w.thrust_limit_n = s.thrust_limit_n;
  w.hold_steps = s.hold_steps;
}
void from_wire(const farm_FarmReference& w, FarmReference& s) {
  s.turbine_id = w.turbine_id;
  s.step = w.step;
  s.effective_step = w.effective_step;
  s.power_reference_w = w.power_reference_w;
  s.thrust_limit_n = w.thrust_limit_n;
  s.hold_steps = w.hold_steps;
}

void to_wire(const PlantTruth& s, farm_PlantTruth& w) {
  w.turbine_id = s.turbine_id;
  w.step = s.step;
  w.wind_m_s = s.wind_m_s;
  w.thrust_n = s.thrust_n;
  w.tower_base_moment_n_m = s.tower_base_moment_n_m;
  w.aero_torque_n_m = s.aero_torque_n_m;
  w.tower_top_displacement_m = s.tower_top_displacement_m;
  w.tower_top_velocity_m_s = s.tower_top_velocity_m_s;
  w.tip_speed_ratio = s.tip_speed_ratio;
  w.power_coefficient = s.power_coefficient;
  w.thrust_coefficient = s.thrust_coefficient;
}
void from_wire(const farm_PlantTruth& w, PlantTruth& s) {
  s.turbine_id = w.turbine_id;
  s.step = w.step;
  s.wind_m_s = w.wind_m_s;
  s.thrust_n = w.thrust_n;
  s.tower_base_moment_n_m = w.tower_base_moment_n_m;
  s.aero_torque_n_m = w.aero_torque_n_m;
  s.tower_top_displacement_m = w.tower_top_displacement_m;
  s.tower_top_velocity_m_s = w.tower_top_velocity_m_s;
  s.tip_speed_ratio = w.tip_speed_ratio;
  s.power_coefficient = w.power_coefficient;
  s.thrust_coefficient = w.thrust_coefficient;
}

void to_wire(const TurbineTrim& s, farm_TurbineTrim& w) {
  w.turbine_id = s.turbine_id;
  w.step = s.step;
  w.wind_m_s = s.wind_m_s;
  w.u_w = s.u_w;
  w.demanded_power_w = s.demanded_power_w;
}
void from_wire(const farm_TurbineTrim& w, TurbineTrim& s) {
  s.turbine_id = w.turbine_id;
  s.step = w.step;
  s.wind_m_s = w.wind_m_s;
  s.u_w = w.u_w;
  s.demanded_power_w = w.demanded_power_w;
}

void to_wire(const FarmStatus& s, farm_FarmStatus& w) {
  w.step = s.step;
  w.demand_w = s.demand_w;
  w.redistributed_w = s.redistributed_w;
  w.available_at_start_w = s.available_at_start_w;
}
void from_wire(const farm_FarmStatus& w, FarmStatus& s) {
  s.step = w.step;
  s.demand_w = w.demand_w;
  s.redistributed_w = w.redistributed_w;
  s.available_at_start_w = w.available_at_start_w;
}

// farm.idl's arrays have bus.h's length, so entry j is entry j on both sides.
static_assert(std::extent_v<decltype(farm_PlantRecord::measurements)> == kPlantRecordTurbines);
static_assert(std::extent_v<decltype(farm_PlantRecord::commands)> == kPlantRecordTurbines);
static_assert(std::extent_v<decltype(farm_PlantRecord::truths)> == kPlantRecordTurbines);

// Every entry, those from `count` on too (zero by bus.h's contract): the record travels as it was
// published, like every other sample.
void to_wire(const PlantRecord& s, farm_PlantRecord& w) {
  w.block = s.block;
  w.step = s.step;
  w.count = s.count;
  for (std::size_t j = 0; j < kPlantRecordTurbines; ++j) {
    to_wire(s.measurements[j], w.measurements[j]);
    to_wire(s.commands[j], w.commands[j]);
    to_wire(s.truths[j], w.truths[j]);
  }
}
void from_wire(const farm_PlantRecord& w, PlantRecord& s) {
  s.block = w.block;
  s.step = w.step;
  s.count = w.count;
  for (std::size_t j = 0; j < kPlantRecordTurbines; ++j) {
    from_wire(w.measurements[j], s.measurements[j]);
    from_wire(w.commands[j], s.commands[j]);
    from_wire(w.truths[j], s.truths[j]);
  }
}

static_assert(std::extent_v<decltype(farm_StatusRecord::statuses)> == kStatusRecordTurbines);

void to_wire(const StatusRecord& s, farm_StatusRecord& w) {
  w.block = s.block;
  w.step = s.step;
  w.count = s.count;
  for (std::size_t j = 0; j < kStatusRecordTurbines; ++j) to_wire(s.statuses[j], w.statuses[j]);
}
void from_wire(const farm_StatusRecord& w, StatusRecord& s) {
  s.block = w.block;
  s.step = w.step;
  s.count = w.count;
  for (std::size_t j = 0; j < kStatusRecordTurbines; ++j) from_wire(w.statuses[j], s.statuses[j]);
}

void to_wire(const Announce& s, farm_Announce& w) {
  w.role = static_cast<std::uint8_t>(s.role);
  w.turbine_id = s.turbine_id;
  w.step = s.step;
  w.state = static_cast<std::uint8_t>(s.state);
  w.protocol_version = s.protocol_version;
  copy_string(s.vendor, w.vendor);
  w.pid = s.pid;
  copy_string(s.run_id, w.run_id);
  w.scenario_hash = s.scenario_hash;
}
void from_wire(const farm_Announce& w, Announce& s) {
  s.role = static_cast<Role>(w.role);
  s.turbine_id = w.turbine_id;
  s.step = w.step;
  s.state = static_cast<ParticipantState>(w.state);
  s.protocol_version = w.protocol_version;
  s.vendor = from_c_string(w.vendor);
  s.pid = w.pid;
  s.run_id = from_c_string(w.run_id);
  s.scenario_hash = w.scenario_hash;
}

void to_wire(const Start& s, farm_Start& w) {
  copy_string(s.run_id, w.run_id);
  w.step = s.step;
  w.n_steps = s.n_steps;
  w.n_turbines = s.n_turbines;
  w.dt_ns = s.dt_ns;
  w.reference_period_steps = s.reference_period_steps;
  w.real_time = s.real_time;
  w.start_wall_ns = s.start_wall_ns;
}
void from_wire(const farm_Start& w, Start& s) {
  s.run_id = from_c_string(w.run_id);
  s.step = w.step;
  s.n_steps = w.n_steps;
  s.n_turbines = w.n_turbines;
  s.dt_ns = w.dt_ns;
  s.reference_period_steps = w.reference_period_steps;
  s.real_time = w.real_time;
  s.start_wall_ns = w.start_wall_ns;
}

void to_wire(const Stop& s, farm_Stop& w) {
  copy_string(s.run_id, w.run_id);
  w.step = s.step;
  w.reason_code = static_cast<std::uint8_t>(s.reason_code);
  copy_string(s.reason, w.reason);
}
void from_wire(const farm_Stop& w, Stop& s) {
  s.run_id = from_c_string(w.run_id);
  s.step = w.step;
  s.reason_code = static_cast<StopReason>(w.reason_code);
  s.reason = from_c_string(w.reason);
}

void to_wire(const ParticipantReport& s, farm_ParticipantReport& w) {
  w.role = static_cast<std::uint8_t>(s.role);
  w.turbine_id = s.turbine_id;
  copy_string(s.run_id, w.run_id);
  w.step = s.step;
  w.rejected_non_finite = s.rejected_non_finite;
  w.rejected_out_of_range = s.rejected_out_of_range;
  w.rejected_unknown_turbine = s.rejected_unknown_turbine;
  w.rejected_past_step = s.rejected_past_step;
  w.rejected_duplicate = s.rejected_duplicate;
  w.mode_switches = s.mode_switches;
  w.controller_rejections = s.controller_rejections;
  w.solver_rhs_evaluations = s.solver_rhs_evaluations;
  w.solver_internal_steps = s.solver_internal_steps;
  w.late_inputs = s.late_inputs;
  w.safe_mode_entries = s.safe_mode_entries;
  w.retakes = s.retakes;
}
void from_wire(const farm_ParticipantReport& w, ParticipantReport& s) {
  s.role = static_cast<Role>(w.role);
  s.turbine_id = w.turbine_id;
  s.run_id = from_c_string(w.run_id);
  s.step = w.step;
  s.rejected_non_finite = w.rejected_non_finite;
  s.rejected_out_of_range = w.rejected_out_of_range;
  s.rejected_unknown_turbine = w.rejected_unknown_turbine;
  s.rejected_past_step = w.rejected_past_step;
  s.rejected_duplicate = w.rejected_duplicate;
  s.mode_switches = w.mode_switches;
  s.controller_rejections = w.controller_rejections;
  s.solver_rhs_evaluations = w.solver_rhs_evaluations;
  s.solver_internal_steps = w.solver_internal_steps;
  s.late_inputs = w.late_inputs;
  s.safe_mode_entries = w.safe_mode_entries;
  s.retakes = w.retakes;
}

// ---- QoS --------------------------------------------------------------------------------------

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

QosPtr endpoint_qos(Topic topic, bool writer, bool real_time) {
  const TopicQos q = topic_qos(topic, real_time);
  QosPtr qos(dds_create_qos());
  dds_qset_reliability(
      qos.get(), DDS_RELIABILITY_RELIABLE,
      std::chrono::duration_cast<std::chrono::nanoseconds>(kWriteBlocking).count());
  dds_qset_durability(qos.get(),
                      q.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  const bool keep_all = writer ? q.writer_keep_all : q.reader_keep_all;
  dds_qset_history(qos.get(), keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST,
                   keep_all ? 1 : q.writer_depth);
  dds_qset_resource_limits(qos.get(), kMaxSamples, kMaxInstances, q.max_samples_per_instance);
  dds_qset_destination_order(qos.get(), DDS_DESTINATIONORDER_BY_RECEPTION_TIMESTAMP);
  if (writer) {
    dds_qset_writer_data_lifecycle(qos.get(), false);
    if (q.transient_local) {
      // What a late joiner gets: Cyclone keeps durability_service.history for it (Fast DDS
      // keeps the writer history, which is the same here).
      dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, q.writer_depth, kMaxSamples,
                                  kMaxInstances, q.max_samples_per_instance);
    }
  }
  dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos.get(), 1, &xcdr1);
  return qos;
}

// ---- the bus ----------------------------------------------------------------------------------

class CycloneBus final : public QueuedBus {
 public:
  explicit CycloneBus(const BusOptions& options) : QueuedBus(options) {
    std::string hint;
    if (options.participant_index != kAutoParticipantIndex) {
      const int port = discovery_port(options.domain_id, options.participant_index);
      hint = ": participant index " + std::to_string(options.participant_index) +
             " needs UDP ports " + std::to_string(port) + " and " + std::to_string(port + 1) +
             ", which another process may hold";
    }
    Domains::acquire(options.domain_id, cyclone_config_xml(options), hint);
    QosPtr pq(dds_create_qos());
    dds_qset_entity_name(pq.get(), options.participant_name.c_str());
    participant_ =
        dds_create_participant(static_cast<dds_domainid_t>(options.domain_id), pq.get(), nullptr);
    if (participant_ < 0) {
      const auto rc = participant_;
      Domains::release(options.domain_id);
      throw std::runtime_error("Cyclone DDS: cannot create a participant in domain " +
                               std::to_string(options.domain_id) + " (" + rc_text(rc) + ")");
    }
    try {
      make_topic<TurbineMeasurement>();
      make_topic<TurbineCommand>();
      make_topic<TurbineStatus>();
      make_topic<FarmReference>();
      make_topic<PlantTruth>();
      make_topic<TurbineTrim>();
      make_topic<FarmStatus>();
      make_topic<PlantRecord>();
      make_topic<StatusRecord>();
      make_topic<Announce>();
      make_topic<Start>();
      make_topic<Stop>();
      make_topic<ParticipantReport>();
      for (Topic t : kAllTopics) {
        if (endpoints_[topic_index(t)].topic == 0) {
          throw std::logic_error("Cyclone DDS: no topic made for " + std::string(topic_name(t)));
        }
      }
    } catch (...) {
      destroy();
      throw;
    }
  }
  ~CycloneBus() override { destroy(); }

  std::size_t matched_readers(Topic topic) const override {
    if (!has_writer(topic)) return 0;
    std::size_t fewest = std::numeric_limits<std::size_t>::max();
    for (const auto& w : endpoints_[topic_index(topic)].writers) {
      dds_publication_matched_status_t st{};
      if (dds_get_publication_matched_status(w->writer, &st) < 0) return 0;
      fewest = std::min<std::size_t>(fewest, st.current_count);
    }
    return fewest;
  }
  std::size_t matched_writers(Topic topic) const override {
    if (!has_reader(topic)) return 0;
    std::size_t fewest = std::numeric_limits<std::size_t>::max();
    for (const dds_entity_t r : endpoints_[topic_index(topic)].readers) {
      dds_subscription_matched_status_t st{};
      if (dds_get_subscription_matched_status(r, &st) < 0) return 0;
      fewest = std::min<std::size_t>(fewest, st.current_count);
    }
    return fewest;
  }
  bool wait_acknowledged(Topic topic, std::chrono::nanoseconds timeout) override {
    if (!has_writer(topic)) return true;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (const auto& w : endpoints_[topic_index(topic)].writers) {
      const auto left = std::max<std::chrono::nanoseconds>(
          deadline - std::chrono::steady_clock::now(), std::chrono::nanoseconds::zero());
      if (dds_wait_for_acks(w->writer, static_cast<dds_duration_t>(left.count())) != DDS_RETCODE_OK)
        return false;
    }
    return true;
  }

 protected:
  void create_reader(Topic topic) override {
    auto& e = endpoints_[topic_index(topic)];
    const std::size_t n = per_turbine(topic) ? options().turbines.size() : 1;
    for (std::size_t slot = 0; slot < n; ++slot) {
      const dds_entity_t parent = per_turbine(topic) ? turbine_subscriber(slot) : participant_;
      dds_listener_t* listener = dds_create_listener(this);
      dds_lset_data_available(listener, e.on_data_available);
      const dds_entity_t reader = dds_create_reader(
          parent, e.topic, endpoint_qos(topic, false, options().real_time).get(), listener);
      dds_delete_listener(listener);  // the reader keeps a copy
      if (reader < 0) {
        throw std::runtime_error("Cyclone DDS: cannot create the reader of " +
                                 std::string(topic_name(topic)) + " (" + rc_text(reader) + ")");
      }
      e.readers.push_back(reader);
    }
  }
  void create_writer(Topic topic) override {
    auto& e = endpoints_[topic_index(topic)];
    const std::size_t n = per_turbine(topic) ? options().turbines.size() : 1;
    for (std::size_t slot = 0; slot < n; ++slot) {
      const dds_entity_t parent = per_turbine(topic)      ? turbine_publisher(slot)
                                  : is_per_turbine(topic) ? every_turbine_publisher()
                                                          : participant_;
      auto w = std::make_unique<Writer>();
      w->writer = dds_create_writer(parent, e.topic,
                                    endpoint_qos(topic, true, options().real_time).get(), nullptr);
      if (w->writer < 0) {
        throw std::runtime_error("Cyclone DDS: cannot create the writer of " +
                                 std::string(topic_name(topic)) + " (" + rc_text(w->writer) + ")");
      }
      e.writers.push_back(std::move(w));
    }
  }
  // The data-available listener runs on Cyclone's receive thread.
  bool receives_on_own_thread() const override { return true; }

  bool write(SampleRef sample, std::size_t slot, bool send_now) override {
    return std::visit(
        [this, slot, send_now](const auto* s) { return write_one(*s, slot, send_now); }, sample);
  }

 private:
  struct Writer {
    dds_entity_t writer = 0;
    std::mutex mutex;  // one write at a time per writer: source times follow the order
    std::int64_t last_source_time_ns = 0;
  };

  struct Endpoint {
    dds_entity_t topic = 0;
    // One, or one per turbine (slot order) for a per_turbine() topic.
    std::vector<dds_entity_t> readers;
    std::vector<std::unique_ptr<Writer>> writers;
    dds_on_data_available_fn on_data_available = nullptr;
  };

  // A turbine's publisher (subscriber): partitions {"", farm.turbine.<id>} ({farm.turbine.<id>}),
  // shared by its per-turbine topics, made on first use (under the endpoint mutex).
  dds_entity_t turbine_publisher(std::size_t slot) {
    if (turbine_publishers_.empty()) turbine_publishers_.resize(options().turbines.size(), 0);
    auto& pub = turbine_publishers_[slot];
    if (pub == 0) {
      const std::string name = turbine_partition(options().turbines[slot]);
      const char* partitions[] = {"", name.c_str()};
      QosPtr q(dds_create_qos());
      dds_qset_partition(q.get(), 2, partitions);
      pub = dds_create_publisher(participant_, q.get(), nullptr);
      if (pub < 0) {
        const auto rc = pub;
        pub = 0;
        throw std::runtime_error("Cyclone DDS: cannot create a turbine's publisher (" +
                                 rc_text(rc) + ")");
      }
    }
    return pub;
  }
  // The publisher of a per-turbine topic's writer on a bus without turbines: partitions
  // {"", farm.turbine.*}, so its samples reach every reader (bus.h), made on first use.
  dds_entity_t every_turbine_publisher() {
    if (every_turbine_publisher_ == 0) {
      const char* partitions[] = {"", kEveryTurbinePartition};
      QosPtr q(dds_create_qos());
      dds_qset_partition(q.get(), 2, partitions);
      const dds_entity_t pub = dds_create_publisher(participant_, q.get(), nullptr);
      if (pub < 0) {
        throw std::runtime_error("Cyclone DDS: cannot create the every-turbine publisher (" +
                                 rc_text(pub) + ")");
      }
      every_turbine_publisher_ = pub;
    }
    return every_turbine_publisher_;
  }
  dds_entity_t turbine_subscriber(std::size_t slot) {
    if (turbine_subscribers_.empty()) turbine_subscribers_.resize(options().turbines.size(), 0);
    auto& sub = turbine_subscribers_[slot];
    if (sub == 0) {
      const std::string name = turbine_partition(options().turbines[slot]);
      QosPtr q(dds_create_qos());
      dds_qset_partition1(q.get(), name.c_str());
      sub = dds_create_subscriber(participant_, q.get(), nullptr);
      if (sub < 0) {
        const auto rc = sub;
        sub = 0;
        throw std::runtime_error("Cyclone DDS: cannot create a turbine's subscriber (" +
                                 rc_text(rc) + ")");
      }
    }
    return sub;
  }

  // Runs on Cyclone's delivery thread (or the writer's, for a local writer).
  template <class T>
  static void on_data_available(dds_entity_t reader, void* arg) {
    static_cast<CycloneBus*>(arg)->take_all<T>(reader);
  }

  // Takes into buffers of this thread's own, not into a loan: dds_return_loan zeroes a loan whole,
  // every sample it can hold (ddsi_sertype_zero_samples over m_loan_size, upstream's dds_read.c),
  // so with a 64-sample loan each listener call swept 72 KiB to take one or two PlantRecords
  // (memset was 6 % of the recorder's receive thread, 0.1 % now). Every wire type is plain data
  // (bounded strings are inline arrays: nothing to free), so a buffer is reused as it is. A
  // listener nested in this thread's publish (local delivery) runs after the copy out.
  template <class T>
  void take_all(dds_entity_t reader) {
    using W = typename Wire<T>::Type;
    static_assert(std::is_trivially_copyable_v<W>, "a wire type with pointers needs a loan");
    constexpr int kChunk = 16;
    thread_local std::array<W, kChunk> samples;
    thread_local std::array<dds_sample_info_t, kChunk> infos;
    std::array<void*, kChunk> ptrs;
    for (int i = 0; i < kChunk; ++i)
      ptrs[static_cast<std::size_t>(i)] = &samples[static_cast<std::size_t>(i)];
    std::vector<Stamped<T>> batch;
    for (;;) {
      const dds_return_t n = dds_take(reader, ptrs.data(), infos.data(), kChunk, kChunk);
      if (n <= 0) break;
      for (dds_return_t i = 0; i < n; ++i) {
        const auto u = static_cast<std::size_t>(i);
        if (!infos[u].valid_data) continue;  // instance-state changes are never a signal
        Stamped<T> s;
        s.source_time_ns = infos[u].source_timestamp;
        from_wire(samples[u], s.sample);
        batch.push_back(std::move(s));
      }
      if (n < kChunk) break;
    }
    deliver_batch(in_source_order(batch));
  }

  template <class T>
  void make_topic() {
    auto& e = endpoints_[topic_index(topic_of<T>)];
    const std::string name(topic_name(topic_of<T>));
    e.topic = dds_create_topic(participant_, Wire<T>::desc(), name.c_str(), nullptr, nullptr);
    if (e.topic < 0) {
      throw std::runtime_error("Cyclone DDS: cannot create topic " + name + " (" +
                               rc_text(e.topic) + ")");
    }
    e.on_data_available = &CycloneBus::on_data_available<T>;
  }

  // Every writer batches (Internal/WriteBatch, network.cpp): a write packs its sample into the
  // writer's pending RTPS message, and dds_write_flush sends that message. So a sample is sent at
  // the first write with `send_now`, or by a write that fails, which must not leave earlier
  // samples behind while the caller retries.
  template <class T>
  bool write_one(const T& sample, std::size_t slot, bool send_now) {
    auto& w = *endpoints_[topic_index(topic_of<T>)].writers[slot];
    typename Wire<T>::Type wire{};
    to_wire(sample, wire);
    std::lock_guard lock(w.mutex);
    const std::int64_t t = monotonic_source_time_ns(w.last_source_time_ns);
    const dds_return_t rc = dds_write_ts(w.writer, &wire, t);
    if (send_now || rc < 0) dds_write_flush(w.writer);
    // Unacknowledged data above the writer's high-water mark, and the writer never waits
    // (kWriteBlocking): nothing was sent, QueuedBus retries.
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    if (rc < 0) {
      throw std::runtime_error("Cyclone DDS: publish on " + std::string(topic_name(topic_of<T>)) +
                               " failed (" + rc_text(rc) + ")");
    }
    return true;
  }

  // Deletes the participant and everything in it (waiting for running listeners) before the
  // queues go away, then lets go of the domain.
  void destroy() noexcept {
    if (participant_ > 0) dds_delete(participant_);
    participant_ = 0;
    Domains::release(options().domain_id);
  }

  dds_entity_t participant_ = 0;
  std::vector<dds_entity_t> turbine_publishers_;   // by slot; 0 until used
  std::vector<dds_entity_t> turbine_subscribers_;  // by slot; 0 until used
  dds_entity_t every_turbine_publisher_ = 0;       // 0 until used
  std::array<Endpoint, kTopicCount> endpoints_;
};

}  // namespace

std::unique_ptr<Bus> make_cyclone_bus(const BusOptions& options) {
  return std::make_unique<CycloneBus>(options);
}

}  // namespace farm::transport::detail
