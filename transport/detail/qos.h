#pragma once
// The QoS of every topic, written once for all adapters (and mirrored in idl/farm.idl's header
// comment for other programs). Both vendors get exactly these values, set explicitly on every
// writer and reader: defaults differ between Fast DDS 2.9 and Cyclone DDS 0.10 (writer durability,
// reader reliability, resource limits; shared/notes/interop_pitfalls.md section 4).
//
//  * RELIABLE everywhere: every input of a computation must arrive.
//  * Per-step data (TurbineMeasurement, TurbineCommand, TurbineStatus, FarmReference, PlantTruth,
//    TurbineTrim, FarmStatus) VOLATILE + KEEP_ALL. Lock-step bounds how far a producer runs ahead
//    of its consumers (about one step), and the adapters drain their readers as samples arrive, so
//    a writer holds only the few samples per instance not yet acknowledged. KEEP_ALL makes the rare
//    overflow block the writer (back-pressure, at most kMaxBlocking, then publish throws) instead
//    of silently overwriting a sample a reader has not got, which would break the bit-identical
//    results. 256 per instance is far above what lock-step needs and bounds the memory a writer can
//    hold for a dead reader until its lease expires.
//  * Run control (Announce, Start, Stop, ParticipantReport) TRANSIENT_LOCAL so a participant that
//    joins late still gets the roster, the start, the stop and the reports; writers KEEP_LAST 1:
//    the latest per instance is what a late joiner needs. Readers are KEEP_ALL so two samples
//    arriving together are both seen.
//  * Resource limits explicit and identical: 65536 instances (every uint16 turbine id; Fast DDS
//    defaults to 10, fewer than a farm's turbines), 256 samples per instance, and the product as
//    the total, so the limits are consistent. Nothing is preallocated from them.
//  * autodispose_unregistered_instances off: we never dispose, and deleting a writer must not
//    look like a signal (interop_pitfalls.md section 2).
#include <chrono>
#include <cstdint>

#include "transport/bus.h"

namespace farm::transport::detail {

inline constexpr std::int32_t kMaxInstances = 65536;
inline constexpr std::int32_t kMaxSamplesPerInstance = 256;
inline constexpr std::int32_t kMaxSamples = kMaxInstances * kMaxSamplesPerInstance;
inline constexpr std::chrono::seconds kMaxBlocking{10};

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
