#pragma once
// What the service loops of every role share: draining the bus into an inbox, the newest sample
// per turbine (real time), waiting through the bus, the check of the conductor's Start against
// the run this process loaded, and the lists that go into messages.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "transport/bus.h"
#include "transport/lockstep/participant.h"
#include "transport/lockstep/step_inbox.h"

namespace farm::transport::service {

using namespace transport::lockstep;
using Steady = std::chrono::steady_clock;

// The plant's Announce in real time: every second at 0.05 s.
inline constexpr long kHeartbeatEverySteps = 20;

// "1, 2, 3" (the first eight, then "and N more").
std::string id_list(const std::vector<std::uint16_t>& ids);

// "1.500000 s": a duration in a message.
std::string seconds(std::chrono::nanoseconds d);

// The agents' roles of turbines `ids` (what the plant and the farm controller read from).
inline std::vector<RoleNeed> agent_roles(const std::vector<std::uint16_t>& ids) {
  std::vector<RoleNeed> out;
  out.reserve(ids.size());
  for (auto id : ids) out.push_back({transport::Role::kAgent, id});
  return out;
}

// The run a process loaded, as the conductor's Start must describe it.
struct ExpectedRun {
  long steps = 0;
  std::size_t turbines = 0;
  std::int64_t dt_ns = 0;
  long reference_period_steps = 1;
  bool real_time = false;
};

// The Start must describe `expected`; otherwise this publishes a Stop and throws RunAborted.
void check_start(Participant& p, const transport::Start& start, const ExpectedRun& expected);

// Takes every sample of T into the inbox, with its writer (StepInbox::expect_writers).
template <class T>
void drain_into(transport::Bus& bus, std::vector<transport::Received<T>>& scratch,
                StepInbox<T>& inbox) {
  scratch.clear();
  bus.take_received_into(scratch);
  inbox.offer_all(scratch);
}

// Whether `writer` may write turbine `turbine_id`'s sample of T by `check` (nullptr: anyone);
// if not, counts and logs the rejection (kForeignWriter) and returns false.
template <class T>
bool writer_allowed(const WriterCheck& check, const T& sample, const WriterId& writer,
                    RejectionCounts& counts, const std::string& owner) {
  if (!check) return true;
  std::uint16_t turbine_id = 0;
  if constexpr (requires { sample.turbine_id; }) turbine_id = sample.turbine_id;
  const auto why = check(turbine_id, writer);
  if (!why) return true;
  counts.count(Rejection::kForeignWriter);
  spdlog::warn("{}: rejected {} for turbine {} at step {}: {}", owner,
               transport::topic_name(transport::topic_of<T>), turbine_id, sample.step, *why);
  return false;
}

// Waits for t through the bus, taking what arrives (a bus with samples pending does not block),
// so that a Stop or a signal still ends the wait at once.
inline void sleep_until(Participant& p, const std::function<void()>& drain, Steady::time_point t,
                        long step) {
  p.wait_until_deadline(
      drain, [] { return false; }, t, step);
}

// The newest valid sample per expected turbine (farm order), whatever its step. Older or equal
// steps than the one held are superseded (counted late); invalid ones and unknown turbines are
// rejected and counted as everywhere; known turbines not expected here are another's.
template <class T>
class Latest {
 public:
  Latest(std::vector<std::uint16_t> ids, std::vector<std::uint16_t> known, Validator<T> validator,
         RejectionCounts& counts, std::uint32_t& late, std::string owner)
      : ids_(std::move(ids)),
        known_(std::move(known)),
        validator_(std::move(validator)),
        counts_(counts),
        late_(late),
        owner_(std::move(owner)),
        latest_(ids_.size()) {}
  // Samples offered with their writer must pass `check` (the roster's writers_of), else they
  // are rejected as kForeignWriter.
  void expect_writers(WriterCheck check) { writer_check_ = std::move(check); }
  void offer_all(const std::vector<transport::Received<T>>& samples) {
    for (const auto& s : samples) offer(s);
  }
  void offer(const transport::Received<T>& r) {
    if (writer_check_ && std::find(ids_.begin(), ids_.end(), r.sample.turbine_id) == ids_.end() &&
        std::find(known_.begin(), known_.end(), r.sample.turbine_id) != known_.end())
      return;  // another participant's turbine
    if (!writer_allowed(writer_check_, r.sample, r.writer, counts_, owner_)) return;
    offer(r.sample);
  }
  void offer_all(const std::vector<T>& samples) {
    for (const auto& s : samples) offer(s);
  }
  void offer(const T& s) {
    const auto it = std::find(ids_.begin(), ids_.end(), s.turbine_id);
    if (it == ids_.end()) {
      if (std::find(known_.begin(), known_.end(), s.turbine_id) != known_.end()) return;
      counts_.count(Rejection::kUnknownTurbine);
      spdlog::warn("{}: rejected {} for unknown turbine {}", owner_,
                   transport::topic_name(transport::topic_of<T>), s.turbine_id);
      return;
    }
    if (validator_) {
      if (auto bad = validator_(s)) {
        counts_.count(bad->first);
        spdlog::warn("{}: rejected {} for turbine {} at step {}: {}", owner_,
                     transport::topic_name(transport::topic_of<T>), s.turbine_id, s.step,
                     bad->second);
        return;
      }
    }
    auto& slot = latest_[static_cast<std::size_t>(it - ids_.begin())];
    if (slot && slot->step >= s.step) {
      ++late_;
      return;
    }
    slot = s;
  }
  const std::vector<std::optional<T>>& all() const { return latest_; }
  const std::optional<T>& at(std::size_t i) const { return latest_[i]; }

 private:
  std::vector<std::uint16_t> ids_;
  std::vector<std::uint16_t> known_;
  Validator<T> validator_;
  WriterCheck writer_check_;
  RejectionCounts& counts_;
  std::uint32_t& late_;
  std::string owner_;
  std::vector<std::optional<T>> latest_;
};

template <class T>
void drain_latest(transport::Bus& bus, std::vector<transport::Received<T>>& scratch,
                  Latest<T>& latest) {
  scratch.clear();
  bus.take_received_into(scratch);
  latest.offer_all(scratch);
}

}  // namespace farm::transport::service
