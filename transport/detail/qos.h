#pragma once
// The QoS of every topic, written once for all adapters (and mirrored in idl/farm.idl's header
// comment for other programs). Both vendors get exactly these values, set explicitly on every
// writer and reader: defaults differ between Fast DDS 2.9 and Cyclone DDS 0.10 (writer durability,
// reader reliability, resource limits; shared/notes/interop_pitfalls.md section 4).
//
//  * RELIABLE everywhere: every input of a computation must arrive.
//  * Per-step data (TurbineMeasurement, TurbineCommand, TurbineStatus, FarmReference, PlantTruth,
//    TurbineTrim, FarmStatus, PlantRecord, StatusRecord) VOLATILE + KEEP_ALL. Lock-step bounds how
//    far a producer runs ahead of its consumers (about one step), and the adapters drain their
//    readers as samples arrive, so a writer holds only the few samples per instance not yet
//    acknowledged. KEEP_ALL makes the rare overflow block the publisher (back-pressure, at most
//    kMaxBlocking, then publish throws; see kWriteBlocking) instead of silently overwriting a
//    sample a reader has not got, which would break the bit-identical results. 256 per instance
//    is far above what lock-step needs and bounds the memory a writer can hold for a dead reader
//    until its lease expires.
//  * Run control (Announce, Start, Stop, ParticipantReport) TRANSIENT_LOCAL so a participant that
//    joins late still gets the roster, the start, the stop and the reports; writers KEEP_LAST 1:
//    the latest per instance is what a late joiner needs. Readers are KEEP_ALL so two samples
//    arriving together are both seen.
//  * Resource limits explicit and identical: 65536 instances (every uint16 turbine id; Fast DDS
//    defaults to 10, fewer than a farm's turbines), 256 samples per instance, and the product as
//    the total, so the limits are consistent. Nothing is preallocated from them.
//  * autodispose_unregistered_instances off: we never dispose, and deleting a writer must not
//    look like a signal (interop_pitfalls.md section 2).
//
// The reliable protocol's timing (not QoS: nothing a peer matches on, but it decides how fast a
// lock-step runs). Data is delivered when it arrives; heartbeats and acknowledgments only free a
// writer's history and repair a lost sample. A lock-step writer publishes one sample per instance
// per step, so a keep-all history fills (and publish blocks) if acknowledgments come less often
// than every kMaxSamplesPerInstance steps, and a lost sample stalls the whole run until the next
// heartbeat repairs it:
//  * kHeartbeatPeriod (Fast DDS): a writer with unacknowledged samples sends a heartbeat at least
//    this often. Fast DDS defaults to 3 s: a writer of 100+ samples a second filled its 256-sample
//    history and blocked until the next heartbeat (11 ms per lock-step step). 50 ms; measured
//    (bench/README.md, issue 5): 20 ms gains nothing, 200 ms makes the join 3 to 5 times slower
//    (run control's late-joiner repairs wait for it). Cyclone uses its own 100 ms default and
//    adapts it to the unacknowledged data.
//  * kFastStepHeartbeatPeriod: the same, for per-step data in lock-step (not real-time) runs. A
//    periodic heartbeat costs a datagram and two wake-ups each way (the writer's event thread,
//    the reader's receive thread, the reader's acknowledgment from its event thread, the writer's
//    receive thread), and every writer with data in flight sends one per period: at 100 turbines
//    (about 500 such writers, 15-20 ms steps) they were a third of the datagrams and of the
//    context switches. Lock-step does not need them to free a history: the piggybacked heartbeat
//    below comes at the latest every ~160 samples of a writer (a datagram is over 100 bytes),
//    before its 256 per instance fill, at any step rate. What the period bounds is the repair of
//    a lost datagram: a loss stalls a lock-step run for a second or two (see
//    kFastStepNackSuppression), never changing its results. So the long period is used only
//    where the kernel grants kSocketReceiveBufferBytes (net.core.rmem_max >= 4 MiB): there no
//    step of the measured runs took over 0.1 s. With Debian's default rmem_max (208 KiB) the
//    farm controller's socket overflows at 100 turbines (it falls behind the relayed steps):
//    51 ms a step with the long timings (p99 1.9 s), 23 ms with the short. Real-time runs keep
//    kHeartbeatPeriod: there a repair must land within a step. Measured (bench/README.md,
//    session 10), 4 MiB buffers: 100 turbines over Fast DDS 18.0-21.8 -> 12.7-14.6 ms a step,
//    650-680 -> 432-441 datagrams and 1035-1070 -> 674-708 context switches a step; 200 ms and
//    500 ms gain less; 1 and 10 turbines unchanged.
//  * Fast DDS also piggybacks a heartbeat on the data once a writer has sent
//    kFastHeartbeatBytes since the last one (its send-buffer size; the default, the socket's,
//    is about 2000 samples, more than the history holds), so acknowledgments keep up with any
//    step rate at a cost proportional to the data (Cyclone adapts its heartbeat rate by itself).
//  * kFastNackSuppression (Fast DDS nackSupressionDuration): Fast DDS marks every sample it sends
//    to a reliable reader "underway" and, with the default 0, arms a timer per send that moves it
//    back to "unacknowledged" at once: a wake-up of the participant's event thread (a context
//    switch) for every sample sent to every reader, about 4 per agent and step. With 10 ms the
//    timer is armed at most once per 10 ms per reader; the only effect on the protocol is that a
//    NACK for a sample sent in the last 10 ms is answered after the next heartbeat instead of
//    at once, which on loopback (no loss) never happens. Measured: 19 -> 9 context switches per
//    step at 1 turbine, 91 -> 64 at 10; 1 turbine 145x -> 195..216x real time (bench/README.md).
//    5 ms and below keep most of the wake-ups; 50 ms is no faster than 10.
//  * kFastStepNackSuppression: the same, for the same per-step data (large buffers only). 10 ms
//    is less than a step from 10 turbines up, so the timer was still armed for nearly every
//    sample; with the heartbeat period (1 s) it is armed once a second. A lost datagram's NACK
//    that comes within 1 s of the send is ignored and repeated after the next heartbeat, so a
//    loss stalls a lock-step run for up to 2 s (results unchanged). Measured (bench/README.md,
//    session 10): 100 turbines over Fast DDS 12.8-17.0 -> 10.4-13.2 ms a step and 637-705 ->
//    202-212 context switches a step; 10 turbines 0.89-0.91 -> 0.79-0.84 ms (relay); 1 turbine
//    unchanged.
//  * kSocketReceiveBufferBytes: a step's samples arrive in bursts (the recorder gets 4 per
//    turbine at once); a datagram that overflows the socket buffer is lost and costs a repair.
#include <chrono>
#include <cstdint>

#include "transport/bus.h"

namespace farm::transport::detail {

inline constexpr std::int32_t kMaxInstances = 65536;
inline constexpr std::int32_t kMaxSamplesPerInstance = 256;
inline constexpr std::int32_t kMaxSamples = kMaxInstances * kMaxSamplesPerInstance;
inline constexpr std::chrono::seconds kMaxBlocking{10};
// The middleware writers' max_blocking_time: they never wait. A full history makes the write
// report it at once, and QueuedBus waits instead (kMaxBlocking, retrying every
// kWriteRetryPeriod) on the publisher's thread, or, on a receive thread acting a step
// (Bus::act_when_ready), hands the sample to the caller's thread: a receive thread that waited
// for acknowledgments would wait for itself, since it is the thread that reads them.
inline constexpr std::chrono::milliseconds kWriteBlocking{0};
inline constexpr std::chrono::milliseconds kWriteRetryPeriod{1};

inline constexpr std::chrono::milliseconds kHeartbeatPeriod{50};
inline constexpr std::chrono::milliseconds kFastStepHeartbeatPeriod{1000};
inline constexpr std::chrono::milliseconds kFastNackSuppression{10};
inline constexpr std::chrono::milliseconds kFastStepNackSuppression = kFastStepHeartbeatPeriod;
inline constexpr std::uint32_t kFastHeartbeatBytes = 16384;
inline constexpr std::uint32_t kSocketReceiveBufferBytes = 4 * 1024 * 1024;

struct TopicQos {
  bool transient_local = false;  // else volatile
  bool writer_keep_all = true;   // else KEEP_LAST writer_depth
  std::int32_t writer_depth = 1;
  bool reader_keep_all = true;
  std::int32_t max_samples_per_instance = kMaxSamplesPerInstance;  // KEEP_ALL bound
};

// Real-time mode (BusOptions::real_time) trades completeness for liveness: a lost reader (an
// agent killed or cut off) stays matched until its participant's lease expires (10 s Cyclone,
// 20 s Fast DDS by default), and a keep-all writer would fill its history for it and block the
// plant. So per-step data is KEEP_LAST kRealTimeDepth: a writer never blocks, and a reader that
// lags by more than that many samples of one turbine loses the oldest (counted as late; the
// recorder lists the gap). FarmReference is also TRANSIENT_LOCAL, so an agent started again mid-run
// gets its turbine's references in force at once (issue 7: late joiners get them).
inline constexpr std::int32_t kRealTimeDepth = 8;

// The participant lease of a lock-step run, both vendors (their defaults, 20 s Fast DDS and 10 s
// Cyclone, in real time). Lock-step never relies on it: a process that dies or falls silent
// fails the run through the protocol's own step and start timeouts, and every process of the run
// then leaves. What a lease does there is fire each remote participant's lease timer once per
// lease in every Fast DDS process, and Debian's Fast DDS 2.9.1 aborts the process (an assertion
// in PDP::check_remote_participant_liveliness) when that timer fires while the participant is
// being removed, as a hundred are when a run ends (bench/README.md, sessions 12 and 13): with an
// hour's lease (the longest Cyclone's configuration accepts) no timer comes due in a run shorter
// than that, among the processes farmsim run starts (an observer started elsewhere announces its
// own). The price, a killed participant staying matched for up to an hour in every process still
// alive, is one lock-step pays anyway: the run fails and its processes leave. Real time keeps the
// defaults: there a lost participant must be dropped while the run goes on (a dead reader costs
// its writers a resend every step), so a real-time run can still meet the abort as it ends.
// Cyclone resends its participant announcement 2 s before its lease ends, at most every
// SPDPInterval (30 s by default), so kCycloneSpdpInterval keeps the 8 s of its default lease.
inline constexpr std::chrono::seconds kLockStepParticipantLease{3600};
inline constexpr std::chrono::seconds kCycloneSpdpInterval{8};

inline TopicQos topic_qos(Topic topic, bool real_time) {
  TopicQos q;
  if (is_run_control(topic)) {
    q.transient_local = true;
    q.writer_keep_all = false;
    q.writer_depth = 1;
  } else if (real_time) {
    q.writer_keep_all = false;
    q.writer_depth = kRealTimeDepth;
    q.transient_local = topic == Topic::kFarmReference;
  }
  return q;
}

}  // namespace farm::transport::detail
