#pragma once
// StepInbox: one lock-step input of a participant — the samples of one topic that it needs for
// each step, one per expected turbine — with the rule that makes a run deterministic and robust
// to bad samples (docs/protocol.md, "Bad samples"):
//  * a step is complete when every expected turbine's sample for it has arrived; its samples
//    are then handed out in farm order (never arrival order);
//  * a sample is checked when it arrives. A sample for a turbine the run does not have, for a
//    step already handed out, for a (turbine, step) already filled, or with a value the
//    validator refuses (NaN, infinity, out of range) is rejected: counted, logged, dropped. It
//    never takes the place of the sample expected, so a run that received bad samples computes
//    what a clean run computes, and if the valid sample never comes the step times out, naming
//    the turbine;
//  * with a writer check (expect_writers), a sample is first checked against its writer: one
//    not written by the participant that holds the sample's role in the roster (roster.h) is
//    rejected as kForeignWriter, logged with its writer, and never looked at further.
// Samples for other turbines that the run does have are not for this participant (every agent
// reads every turbine's topic) and are ignored without counting when `ignore_others` is set.
#include <spdlog/spdlog.h>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "transport/bus.h"

namespace farm::transport::lockstep {

enum class Rejection : std::uint8_t {
  kNonFinite,
  kOutOfRange,
  kUnknownTurbine,
  kPastStep,
  kDuplicate,
  kForeignWriter  // not written by the participant the roster says owns it (roster.h)
};

struct RejectionCounts {
  std::uint32_t non_finite = 0;
  std::uint32_t out_of_range = 0;
  std::uint32_t unknown_turbine = 0;
  std::uint32_t past_step = 0;
  std::uint32_t duplicate = 0;
  std::uint32_t foreign_writer = 0;
  void count(Rejection r);
  std::uint32_t total() const {
    return non_finite + out_of_range + unknown_turbine + past_step + duplicate + foreign_writer;
  }
  void add_to(ParticipantReport& report) const;
};

// A validator returns nothing for a good sample, or the rejection and a description.
template <class T>
using Validator = std::function<std::optional<std::pair<Rejection, std::string>>(const T&)>;

// Whether turbine `turbine_id`'s sample may come from `writer`: nothing if so, else why not
// (Roster::writers_of: the writer, the role it announced, the one expected).
using WriterCheck =
    std::function<std::optional<std::string>(std::uint16_t turbine_id, const WriterId& writer)>;

// The step a sample belongs to (FarmReference: the step it takes effect from).
template <class T>
std::int64_t step_of(const T& s) {
  if constexpr (std::is_same_v<T, FarmReference>) {
    return s.effective_step;
  } else {
    return s.step;
  }
}

template <class T>
class StepInbox {
 public:
  // expected: the turbine ids wanted, in farm order; known: every turbine id of the run.
  StepInbox(std::string_view owner, std::vector<std::uint16_t> expected,
            std::vector<std::uint16_t> known, Validator<T> validator, RejectionCounts& counts)
      : owner_(owner),
        expected_(std::move(expected)),
        known_(std::move(known)),
        validator_(std::move(validator)),
        counts_(counts) {}

  // From now on a sample offered with its writer (offer(const Received<T>&)) must pass `check`,
  // else it is rejected as kForeignWriter, before anything else is looked at.
  void expect_writers(WriterCheck check) { writer_check_ = std::move(check); }

  // Files or rejects one sample and its writer: a sample of another participant's turbine is
  // ignored; one whose writer fails the writer check (expect_writers) is rejected
  // (kForeignWriter), whatever it holds, and never takes the place of the owner's; the rest as
  // offer(const T&).
  void offer(const Received<T>& r) {
    if (writer_check_) {
      bool is_known = false;
      for (auto k : known_) is_known = is_known || k == r.sample.turbine_id;
      if (is_known && !slot_of(r.sample.turbine_id)) return;  // another participant's turbine
      if (auto why = writer_check_(r.sample.turbine_id, r.writer))
        return reject(r.sample, Rejection::kForeignWriter, *why);
    }
    offer(r.sample);
  }
  void offer_all(const std::vector<Received<T>>& samples) {
    for (const auto& s : samples) offer(s);
  }

  // Files or rejects one sample, whoever wrote it. `next_step`: the first step not yet handed
  // out.
  void offer(const T& s) {
    const auto id = s.turbine_id;
    bool is_known = false;
    for (auto k : known_) is_known = is_known || k == id;
    if (!is_known) return reject(s, Rejection::kUnknownTurbine, "unknown turbine");
    const auto slot = slot_of(id);
    if (!slot) return;  // another participant's turbine
    if (auto bad = validator_ ? validator_(s) : std::nullopt)
      return reject(s, bad->first, bad->second);
    const std::int64_t step = step_of(s);
    if (step < next_step_) {
      if (late_) {  // real time: it missed its deadline, which is not a fault of the sample
        ++*late_;
        return;
      }
      return reject(s, Rejection::kPastStep, "step already completed");
    }
    auto& row = pending_[step];
    if (row.empty()) row.resize(expected_.size());
    if (row[*slot]) return reject(s, Rejection::kDuplicate, "a second sample for this step");
    row[*slot] = s;
  }
  void offer_all(const std::vector<T>& samples) {
    for (const auto& s : samples) offer(s);
  }

  bool complete(std::int64_t step) const {
    auto it = pending_.find(step);
    if (it == pending_.end()) return expected_.empty();
    for (const auto& s : it->second)
      if (!s) return false;
    return true;
  }
  // True if turbine `id`'s sample for `step` is filed (or the step is already handed out).
  bool has(std::int64_t step, std::uint16_t id) const {
    if (step < next_step_) return true;
    const auto slot = slot_of(id);
    auto it = pending_.find(step);
    return slot && it != pending_.end() && it->second[*slot].has_value();
  }
  // The expected turbines whose sample for `step` has not arrived.
  std::vector<std::uint16_t> missing(std::int64_t step) const {
    std::vector<std::uint16_t> out;
    auto it = pending_.find(step);
    for (std::size_t i = 0; i < expected_.size(); ++i)
      if (it == pending_.end() || !it->second[i]) out.push_back(expected_[i]);
    return out;
  }
  // Hands out a complete step in farm order; every earlier step is dropped and from then on
  // counts as past.
  std::vector<T> take(std::int64_t step) {
    std::vector<T> out;
    out.reserve(expected_.size());
    if (auto it = pending_.find(step); it != pending_.end())
      for (auto& s : it->second) out.push_back(*s);
    skip_to(step + 1);
    return out;
  }
  // Real time: hands out what arrived for `step` by its deadline (farm order, nullopt where a
  // turbine's sample is missing); like take, earlier steps are dropped and later arrivals for it
  // are late.
  std::vector<std::optional<T>> take_available(std::int64_t step) {
    std::vector<std::optional<T>> out(expected_.size());
    if (auto it = pending_.find(step); it != pending_.end()) out = std::move(it->second);
    skip_to(step + 1);
    return out;
  }
  // Real time: a sample for a step already handed out increments *counter (late) instead of
  // being rejected as from the past (nullptr: rejected, the lock-step rule).
  void count_past_as_late(std::uint32_t* counter) { late_ = counter; }
  // Hands out no step before `step`: what is filed for the steps in between is rejected (past
  // step, `why`), and so is what comes for them later. An agent does this for the steps a
  // reference holds for (FarmReference::hold_steps): no other may take effect there.
  void reject_before(std::int64_t step, const std::string& why) {
    for (auto it = pending_.begin(); it != pending_.end() && it->first < step;
         it = pending_.erase(it))
      for (const auto& s : it->second)
        if (s) reject(*s, Rejection::kPastStep, why);
    skip_to(step);
  }
  // Drops every step before `step` (a participant that does not need them).
  void skip_to(std::int64_t step) {
    pending_.erase(pending_.begin(), pending_.lower_bound(step));
    if (step > next_step_) next_step_ = step;
  }
  std::int64_t next_step() const { return next_step_; }

 private:
  std::optional<std::size_t> slot_of(std::uint16_t id) const {
    for (std::size_t i = 0; i < expected_.size(); ++i)
      if (expected_[i] == id) return i;
    return std::nullopt;
  }
  void reject(const T& s, Rejection r, const std::string& why) {
    counts_.count(r);
    spdlog::warn("{}: rejected {} for turbine {} at step {}: {}", owner_, topic_name(topic_of<T>),
                 s.turbine_id, step_of(s), why);
  }

  std::string owner_;
  std::vector<std::uint16_t> expected_;
  std::vector<std::uint16_t> known_;
  Validator<T> validator_;
  WriterCheck writer_check_;
  RejectionCounts& counts_;
  std::int64_t next_step_ = 0;
  std::uint32_t* late_ = nullptr;
  std::map<std::int64_t, std::vector<std::optional<T>>> pending_;
};

// The validators of the inputs that feed a computation.
std::optional<std::pair<Rejection, std::string>> check_command(const TurbineCommand& c);
std::optional<std::pair<Rejection, std::string>> check_reference(const FarmReference& r);
std::optional<std::pair<Rejection, std::string>> check_measurement(const TurbineMeasurement& m);
std::optional<std::pair<Rejection, std::string>> check_status(const TurbineStatus& s);

}  // namespace farm::transport::lockstep
