#pragma once
// farm::transport: the bus between the plant, the turbine agents, the farm controller and the
// recorder. The only part of the project that knows DDS exists; this header includes none.
//
// Samples are plain structs generated from idl/farm.idl, field by field (SI units, unit suffixes in
// names). A Bus is one participant: it publishes samples, queues what arrives on the topics it
// subscribed to, and hands them out with a non-blocking take in arrival order; wait() blocks
// (condition variable, no polling) until something arrives, a timeout passes or interrupt().
// make_bus() picks the adapter at run time:
//   kInProcess  a process-local broker (unit tests, in-process runs): no threads, no sockets;
//   kFast       Fast DDS 2.9 (C++ API);
//   kCyclone    Cyclone DDS 0.10 (C API).
// Every adapter behaves the same: a bus receives its own samples on topics it subscribed to (as
// DDS does); run control (Announce, Start, Stop, ParticipantReport) is kept for late subscribers
// (transient-local, the latest per instance and writer); per-step data (TurbineMeasurement,
// TurbineCommand, TurbineStatus, FarmReference, PlantTruth, TurbineTrim, FarmStatus, PlantRecord,
// StatusRecord)
// is not (volatile); a reader that has matched a writer gets every sample the writer publishes
// from then on (reliable, keep-all: nothing is overwritten).
// Per publisher, samples are taken in publish order, across instances; between publishers, in
// arrival order. (Both middlewares hand samples out grouped by instance; the DDS adapters take
// them as they arrive and restore each writer's order from its source timestamps.)
//
// QoS (identical for every vendor, see idl/farm.idl): per-step data RELIABLE + VOLATILE +
// KEEP_ALL (256 samples per instance in flight before publish blocks, up to 10 s); run control
// RELIABLE + TRANSIENT_LOCAL, writers KEEP_LAST 1, readers KEEP_ALL.
//
// Per-turbine routing (BusOptions::turbines; the services set it): TurbineMeasurement,
// TurbineTrim and FarmReference are one agent's inputs, but without it every agent receives
// every turbine's (N x N samples a step). With it, each listed turbine gets its own writer in the
// DDS partitions {"", farm.turbine.<id>} and its own reader in farm.turbine.<id>, so discovery
// matches an agent with its own turbine's writers only and no other turbine's sample is ever sent
// to it. A bus without `turbines` has one reader per topic in the default partition "", which
// matches every writer (the default partition's readers of other programs, e.g. a monitor, get
// every turbine's samples too), and writes a per-turbine topic in {"", farm.turbine.*}: the
// wildcard matches every turbine's reader, so its samples reach every reader (a bus listing K
// turbines gets each such sample once per listed turbine's reader). A program not using this
// transport reaches the agents by writing in farm.turbine.<id> (or farm.turbine.*); in the default
// partition alone it reaches the default partition only. Both vendors use the same partitions
// (both match a wildcard on one side against a name on the other), so they match each other.
//
// Network (BusOptions::network): kLoopback (default) sends and announces on 127.0.0.1 only, with
// unicast discovery; kPeers discovers the listed hosts by unicast; kMulticast uses the vendors'
// default interfaces and multicast discovery. Two buses see each other only with the same
// domain id (each domain has its own ports), so one domain id per run isolates runs on a host
// (see domain_lease.h).
//
// Thread safety: every member function may be called from any thread, concurrently.
// Matching is asynchronous over DDS: a sample published before the remote reader matched the
// writer is not delivered to it (volatile topics). matched_readers()/matched_writers() tell what
// discovery has done; readiness between processes is an application handshake (Announce).
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "idl/farm_messages.h"
#include "transport/security/security_options.h"
#include "transport/writer_id.h"

namespace farm::transport {

// ---- samples and topics ----------------------------------------------------------------------
//
// Generated from idl/farm.idl (idl/generate.py): the sample structs, their constants and enums
// (kMaxStringBytes, kPlantRecordTurbines, Role, ...), Topic with kAllTopics and topic_name(),
// TopicOf<T> / topic_of<T>, Messages (every sample type) and Schema<T>::fields (the field list
// behind for_each_field).

// A pointer to one sample of any type, to a vector of them, to a vector to take into.
template <class T>
using SamplePtr = const T*;
template <class T>
using SamplesPtr = const std::vector<T>*;
template <class T>
using SampleOutPtr = std::vector<T>*;
template <class T>
using ReceivedOutPtr = std::vector<Received<T>>*;
using SampleRef = Messages::ApplyEach<std::variant, SamplePtr>;
using SamplesRef = Messages::ApplyEach<std::variant, SamplesPtr>;
using SampleOutRef = Messages::ApplyEach<std::variant, SampleOutPtr>;
using ReceivedOutRef = Messages::ApplyEach<std::variant, ReceivedOutPtr>;

// True for Announce, Start, Stop and ParticipantReport (transient-local: kept for late
// subscribers).
bool is_run_control(Topic topic);
// True for TurbineMeasurement, TurbineTrim and FarmReference: what one agent reads of one turbine
// (routed per turbine when BusOptions::turbines is set).
bool is_per_turbine(Topic topic);
// True for TurbineCommand and TurbineStatus: what one agent writes of one turbine (routed per
// turbine too on a secured bus with turbines: BusOptions::security).
bool is_turbine_output(Topic topic);
// The DDS partition of a turbine's per-turbine samples: "farm.turbine.<id>".
std::string turbine_partition(std::uint16_t turbine_id);
// The partition (a wildcard) that a bus without turbines writes per-turbine samples in, besides "".
inline constexpr const char* kEveryTurbinePartition = "farm.turbine.*";

// ---- options --------------------------------------------------------------------------------

enum class Vendor : std::uint8_t { kInProcess, kFast, kCyclone };
enum class Network : std::uint8_t { kLoopback, kPeers, kMulticast };

// "inproc" | "fast" | "cyclone"; "loopback" | "peers" | "multicast". Parsing throws
// std::invalid_argument naming the accepted values.
std::string_view to_string(Vendor vendor);
Vendor parse_vendor(std::string_view text);
std::string_view to_string(Network network);
Network parse_network(std::string_view text);

// Domain ids usable with both vendors: the RTPS port formula 7400 + 250 d + 10 + 2 i must stay
// below 65536 for every participant index i in use.
inline constexpr int kMaxDomainId = 232;
// Participant indices probed by unicast discovery (kLoopback, kPeers) per host and domain:
// Fast DDS maxInitialPeersRange, Cyclone MaxAutoParticipantIndex (0.10 probes 0..max-1; see
// network.cpp). Covers every process of both vendors in one domain on one host; 120 is the most
// the domain's port block holds.
inline constexpr int kDefaultParticipantsPerHost = 32;
inline constexpr int kMaxParticipantsPerHost = 120;
// BusOptions::participant_index: the lowest index whose ports are free when the bus is made.
inline constexpr int kAutoParticipantIndex = -1;

struct BusOptions {
  Vendor vendor = Vendor::kInProcess;
  int domain_id = 0;  // 0..kMaxDomainId
  Network network = Network::kLoopback;
  // kPeers: the hosts to discover (IPv4 addresses or host names, resolved when the bus is made),
  // including this host if other participants of the run are on it.
  std::vector<std::string> peers;
  std::string participant_name = "farm";  // shown by DDS tools; <= kMaxStringBytes
  int participants_per_host = kDefaultParticipantsPerHost;
  // The participant index (its RTPS ports: 7400 + 250 d + 10 + 2 i and + 11), 0..
  // participants_per_host-1, or kAutoParticipantIndex. A fixed index whose ports are taken:
  // Cyclone DDS fails (make_bus throws std::runtime_error naming the index and its ports); Fast
  // DDS opens other ports and starts, reachable then only by those it announces itself to.
  int participant_index = kAutoParticipantIndex;
  // Unicast discovery (kLoopback, kPeers): the participant indices this bus announces itself to
  // on every peer host. Empty (the default): every index 0..participants_per_host-1. A bus
  // still answers any participant that announces itself to it (both vendors reply to a new
  // participant at once), so the two sides discover each other when either one probes the
  // other. farmsim run gives the plant, the farm controller and the recorder fixed indices and
  // has each agent announce itself to those three only: agents never talk to each other, and
  // announcing every agent to every agent makes discovery N x N (every agent learns every other
  // agent's endpoints: at 100 turbines, minutes of discovery traffic on 2 cores and 10 MiB more
  // per agent; bench/README.md).
  std::vector<int> announce_to;
  // Per-turbine routing of the per-turbine topics (is_per_turbine; see the header comment): the
  // turbines this bus publishes or reads them for. The plant and the farm controller list every
  // turbine of the run, an agent its own, the recorder every turbine (or none). Empty (the
  // default): one writer and one reader per topic, the reader in the default partition, the
  // writer of a per-turbine topic also in farm.turbine.* (see the header comment), so the reader
  // gets every turbine's samples and the writer reaches every reader. When set:
  //  * publishing a per-turbine sample of a turbine not listed throws std::invalid_argument;
  //  * matched_readers()/matched_writers() of a per-turbine topic are the smallest count over
  //    the listed turbines: every turbine's writer has matched at least that many readers (an
  //    agent and the recorder for a measurement: 2), every turbine's reader that many writers;
  //  * publish order holds per turbine; between turbines, samples are taken in arrival order.
  // Ids must be distinct (make_bus throws std::invalid_argument otherwise).
  std::vector<std::uint16_t> turbines;
  // Real-time mode's QoS (detail/qos.h): per-step writers KEEP_LAST, so a lost reader never
  // blocks them; FarmReference transient-local for agents that join mid-run. Every participant
  // of a run uses the same mode (Start.real_time), else the durabilities do not match.
  bool real_time = false;
  // DDS Security (transport/security/security_options.h): the participant authenticates with
  // these files, encrypts or signs as the governance says, and may only publish and subscribe
  // what its permissions allow. TurbineCommand and TurbineStatus are then routed per turbine as
  // well, and per-turbine endpoints are in their turbine's partition only. make_bus checks the
  // files first (check_security_files: core::ConfigError). In-process buses ignore it.
  // matched_writers() of TurbineCommand and TurbineStatus is then the sum over the turbines'
  // readers (each matches its own agent), the count a plain bus's one reader gives; a secured
  // bus without turbines reads the per-turbine topics in farm.turbine.*.
  std::optional<SecurityOptions> security;
};

// ---- the bus --------------------------------------------------------------------------------

enum class WaitResult : std::uint8_t { kData, kTimeout, kInterrupted };

class Bus {
 public:
  virtual ~Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  virtual const BusOptions& options() const = 0;

  // Creates the reader of a topic (idempotent). Only subscribed topics are queued; samples
  // published before the reader matched are not received (except run control, which is
  // transient-local). Throws std::runtime_error if the middleware refuses.
  virtual void subscribe(Topic topic) = 0;
  // Creates the writer of a topic ahead of the first publish (idempotent), so that discovery can
  // match it before data flows. publish() creates it on first use otherwise.
  virtual void advertise(Topic topic) = 0;
  template <class T>
  void subscribe() {
    subscribe(topic_of<T>);
  }
  template <class T>
  void advertise() {
    advertise(topic_of<T>);
  }

  // Publishes one sample to every matched reader, this bus's own included. Throws
  // std::invalid_argument for a string longer than kMaxStringBytes or containing a NUL (nothing
  // is sent), std::runtime_error if the middleware fails (for example a reader stopped
  // acknowledging and the writer's history stayed full for 10 s).
  template <class T>
  requires is_message<T>
  void publish(const T& sample) { publish_sample(SampleRef{&sample}); }
  // Publishes the samples in order, as publish() one by one would (same delivery, same errors).
  // An adapter may pack them into fewer datagrams: Cyclone DDS sends what one writer wrote for
  // one set of readers as one RTPS message, up to its maximum message size
  // (General/MaxMessageSize, 14720 bytes), so the 17 PlantRecords of a 100-turbine step leave the
  // plant as 2 datagrams instead of 17 and wake the recorder twice, not 17 times. Fast DDS and
  // in-process send them one by one. With per-turbine routing (BusOptions::turbines) each
  // turbine has its own writer: a turbine's samples share datagrams when they are contiguous.
  template <class T>
  requires is_message<T>
  void publish_all(const std::vector<T>& samples) { publish_samples(SamplesRef{&samples}); }
  // Non-blocking: moves every sample received so far on the topic to the end of `out`, oldest
  // first, and returns how many. Throws std::logic_error if the topic was not subscribed.
  template <class T>
  requires is_message<T> std::size_t take_into(std::vector<T>& out) {
    return take_samples(SampleOutRef{&out});
  }
  template <class T>
  std::vector<T> take() {
    std::vector<T> out;
    take_into(out);
    return out;
  }
  // As take_into(), with each sample's writer as the middleware reports it (writer_id.h): what
  // the roster checks (transport/lockstep/roster.h). take_into() drops the writers.
  template <class T>
  requires is_message<T> std::size_t take_received_into(std::vector<Received<T>>& out) {
    return take_received(ReceivedOutRef{&out});
  }

  // This bus's own participant: the prefix of every writer it has (its own samples come back
  // with it).
  virtual ParticipantId local_participant() const = 0;
  // Whether discovery still knows participant `id` (this bus's reader of Announce has matched a
  // writer of it; false while Announce is not subscribed). A participant that ended, was killed
  // or lost its network stays known until its lease runs out (docs/protocol.md, "QoS").
  virtual bool participant_alive(const ParticipantId& id) const = 0;

  // Blocks until some subscribed topic holds a sample to take (kData, at once if one is already
  // queued), `timeout` has passed (kTimeout; at once for a timeout <= 0), or interrupt() was
  // called (kInterrupted). An interrupt() ends the wait in progress, or the next one if none is;
  // interrupts before a wait coalesce into one. Never a busy loop: it sleeps on a condition
  // variable that the receive path signals.
  virtual WaitResult wait(std::chrono::nanoseconds timeout) = 0;
  virtual void interrupt() = 0;

  // Like wait(), but wakes the caller only when its input set is complete, not for every sample
  // (a lock-step participant needs N samples a step; waking its thread for each costs two context
  // switches, which on 2 cores are most of a step). While the caller blocks here, the receive path
  // (a middleware thread, or the publisher's thread in-process) calls drain() then ready() after
  // each delivery, one delivery at a time and never concurrently with the caller, and wakes the
  // caller (kData) once ready() is true or a sample is still queued after drain() (a topic drain()
  // does not take, e.g. a Stop). If drain() or ready() throws there, wait_ready() rethrows it in
  // the caller. At once (kData) if a sample is queued on entry: the caller drains first.
  // Like a DDS QueryCondition: what is computed does not change, only when the caller wakes.
  // drain() and ready() must not block, publish or wait.
  virtual WaitResult wait_ready(std::chrono::nanoseconds timeout,
                                const std::function<void()>& drain,
                                const std::function<bool()>& ready) = 0;

  // Like wait_ready(), but the step runs where its inputs complete: once ready() is true, the
  // receive path calls act() (it takes the inputs, computes, publishes) and then drain() and
  // ready() again, acting as long as act() returns true (false: the caller's work is done). On a
  // DDS bus that is the middleware's receive thread: a lock-step process then wakes once per step
  // (its receive thread) instead of twice (receive thread, then the caller's), and a thread
  // switch costs more than a step's computation on this kind of VM. Returns kData when act()
  // returned false, or a sample drain() does not take is queued (a Stop), or, on a bus whose
  // receive path is the publisher's own thread (in-process: acting there would run every
  // participant's steps inside one publish), as soon as ready() is true: the caller then acts
  // itself. kTimeout when `timeout` passed since the call or the last act(); kInterrupted. If
  // drain(), ready() or act() throws there, act_when_ready() rethrows it in the caller. act() may
  // publish; it must not wait.
  virtual WaitResult act_when_ready(std::chrono::nanoseconds timeout,
                                    const std::function<void()>& drain,
                                    const std::function<bool()>& ready,
                                    const std::function<bool()>& act) = 0;

  // Diagnostics, from discovery (this bus's own endpoints included): how many readers the
  // writer of `topic` has matched (0 while not advertised), and how many writers its reader has
  // matched (0 while not subscribed). Matching is not readiness: see the header comment.
  virtual std::size_t matched_readers(Topic topic) const = 0;
  virtual std::size_t matched_writers(Topic topic) const = 0;

  // Blocks until every reader that the writers of `topic` have matched has acknowledged every
  // sample published on them (true), or `timeout` has passed (false). True at once if the topic
  // has no writer here, or in-process (delivery is done when publish() returns). A process that
  // publishes its last word (the conductor's Stop) waits here before deleting its participant:
  // a reliable sample is resent only while its writer exists.
  virtual bool wait_acknowledged(Topic topic, std::chrono::nanoseconds timeout) = 0;

 protected:
  Bus() = default;

  // What publish(), publish_all() and take_into() do, for the sample type in the variant.
  virtual void publish_sample(SampleRef sample) = 0;
  virtual void publish_samples(SamplesRef samples) = 0;
  virtual std::size_t take_samples(SampleOutRef out) = 0;
  virtual std::size_t take_received(ReceivedOutRef out) = 0;
};

// Makes a bus. Throws std::invalid_argument for bad options (domain id out of range, a
// participants_per_host that leaves the domain's port block, kPeers without peers or with a peer
// that does not resolve, a participant name that is too long) and std::runtime_error if the
// middleware cannot create the participant.
std::unique_ptr<Bus> make_bus(const BusOptions& options);

}  // namespace farm::transport
