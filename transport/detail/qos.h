#pragma once
// The QoS of every topic, written once for all adapters (and mirrored in idl/farm.idl's header
// comment for other programs). Both vendors get exactly these values, set explicitly on every
// writer and reader, because their defaults differ (docs/protocol.md, "QoS"):
//  * RELIABLE everywhere: every input of a computation must arrive.
//  * Per-step data VOLATILE + KEEP_ALL, kMaxSamplesPerInstance per instance: a full history
//    blocks the publisher (kMaxBlocking, then publish throws) rather than overwrite a sample a
//    reader has not got. Real time: KEEP_LAST kRealTimeDepth (a lost reader never blocks a
//    writer) and FarmReference TRANSIENT_LOCAL (a restarted agent gets its references at once).
//  * Run control (Announce, Start, Stop, ParticipantReport) TRANSIENT_LOCAL, writers KEEP_LAST 1
//    (the latest per instance is what a late joiner needs), readers KEEP_ALL.
//  * Resource limits explicit and identical: kMaxInstances (every uint16 turbine id),
//    kMaxSamplesPerInstance, and their product as the total.
//  * autodispose_unregistered_instances off: deleting a writer is never a signal.
// The reliable protocol's timing is not QoS (no peer matches on it), but it bounds how fast a
// lock-step step can be and how long a lost datagram stalls a run:
//  * kHeartbeatPeriod: a Fast DDS writer with unacknowledged samples heartbeats at least this
//    often (Cyclone adapts its own); kFastHeartbeatBytes: it also piggybacks one on the data
//    after this many bytes, so acknowledgments keep up with any step rate.
//  * kFastNackSuppression (Fast DDS nackSupressionDuration): how often a reliable writer may
//    arm its per-reader "underway" timer.
//  * kFastStepHeartbeatPeriod, kFastStepNackSuppression: the same for per-step data in lock-step,
//    used only where the kernel grants kSocketReceiveBufferBytes; a lost datagram then stalls a
//    run for up to twice the period, never changing its results.
//  * kLockStepParticipantLease, kCycloneSpdpInterval: the participant lease of a lock-step run
//    on both vendors (lock-step detects a lost process by its own timeouts; a lease timer firing
//    while a participant is removed can abort a Debian Fast DDS 2.9.1 process), and Cyclone's
//    announcement interval under it. Real time keeps the vendors' default leases.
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

// When a bus is destroyed, its writers wait at most this long in all for their reliable readers
// to acknowledge what they wrote (Cyclone's WriterLingerDuration, Fast DDS's
// Publisher::wait_for_acknowledgments), so that a reader that is not part of the lock-step, an
// observer, gets a run's last samples even when one of their datagrams was lost and waits for a
// repair: a lock-step writer heartbeats every kFastStepHeartbeatPeriod, and the repair comes
// after the next heartbeat. A reader that is gone makes a process's exit this much later.
inline constexpr std::chrono::seconds kWriterLinger{3};

struct TopicQos {
  bool transient_local = false;  // else volatile
  bool writer_keep_all = true;   // else KEEP_LAST writer_depth
  std::int32_t writer_depth = 1;
  bool reader_keep_all = true;
  std::int32_t max_samples_per_instance = kMaxSamplesPerInstance;  // KEEP_ALL bound
};

// Real time: a lost reader stays matched until its lease expires, and a keep-all writer would fill
// its history for it and block the plant; a reader that lags by more than kRealTimeDepth samples
// of one turbine loses the oldest (counted as late; the recorder lists the gap).
inline constexpr std::int32_t kRealTimeDepth = 8;

// An hour: the longest Cyclone's configuration accepts, so no lease timer comes due in a run
// (a killed participant then stays matched for up to an hour, which lock-step pays anyway: the
// run fails and its processes leave). Cyclone resends its announcement 2 s before its lease ends
// and at most every SPDPInterval (30 s by default), so kCycloneSpdpInterval keeps its 8 s.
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
