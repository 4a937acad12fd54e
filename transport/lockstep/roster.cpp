#include "transport/lockstep/roster.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <utility>

#include "transport/lockstep/participant.h"
#include "transport/security/identity.h"
#include "transport/security/security_options.h"

namespace farm::transport::lockstep {

namespace {
constexpr auto kRefreshPeriod = std::chrono::milliseconds(500);

std::string hex(const GuidPrefixHead& head) {
  std::string s;
  append_hex(s, head.data(), head.size());
  return s;
}
}  // namespace

std::string role_key_name(const RoleKey& key) {
  if (key.role == Role::kAgent) return "agent of turbine " + std::to_string(key.turbine_id);
  if (key.role == Role::kRecorder) return "recorder (conductor)";
  return std::string(role_name(key.role));
}

Roster::Roster(std::string owner, std::string run_id, const Bus& bus, RejectionCounts& counts)
    : owner_(std::move(owner)),
      run_id_(std::move(run_id)),
      bus_(bus),
      secured_(bus.options().security.has_value() && bus.options().vendor != Vendor::kInProcess),
      counts_(counts) {}

bool Roster::identity_names_locked(const RoleKey& key, const ParticipantId& participant) {
  auto it = identity_heads_.find(key);
  if (it == identity_heads_.end())
    it = identity_heads_
             .emplace(key, identity_guid_heads(security_participant_name(key.role, key.turbine_id)))
             .first;
  return guid_names_identity(participant, it->second);
}

bool Roster::offer(const Received<Announce>& r) {
  const Announce& a = r.sample;
  // Observers hold no role and may not know the run id (a third-party client from the IDL
  // alone): every one is passed on, as the recorder counted them before the roster.
  if (a.role == Role::kObserver) return true;
  if (a.run_id != run_id_) return false;
  const RoleKey key{a.role, a.role == Role::kAgent ? a.turbine_id : std::uint16_t{0}};
  std::lock_guard lock(mutex_);
  announced_[r.writer.participant] = key;
  if (secured_ && !identity_names_locked(key, r.writer.participant)) {
    // A participant the CAs admitted under another identity: it never holds the role nor
    // contends for it.
    counts_.count(Rejection::kForeignWriter);
    if (impostors_.insert({r.writer.participant, key}).second) {
      const auto& heads = identity_heads_.at(key);
      spdlog::warn(
          "{}: rejected Announce of {} from participant {} (pid {}, {}): its certificate is not "
          "{}'s (a secured participant's GUID derives from its certificate's subject; {}'s "
          "begins {} on Cyclone DDS, {} on Fast DDS)",
          owner_, role_key_name(key), to_string(r.writer.participant), a.pid, a.vendor,
          security_participant_name(key.role, key.turbine_id),
          security_participant_name(key.role, key.turbine_id), hex(heads[0]), hex(heads[1]));
    }
    return false;
  }
  auto it = held_.find(key);
  if (it == held_.end()) {
    held_[key] = {r.writer.participant, a.state};
    spdlog::debug("{}: roster: {} is participant {}", owner_, role_key_name(key),
                  to_string(r.writer.participant));
    return true;
  }
  if (it->second.participant == r.writer.participant) {
    it->second.state = a.state;
    return true;
  }
  // A second participant for a role already held.
  counts_.count(Rejection::kForeignWriter);
  auto& list = contenders_[key];
  const auto same = std::find_if(list.begin(), list.end(), [&](const Contender& c) {
    return c.participant == r.writer.participant;
  });
  if (same == list.end()) {
    spdlog::warn(
        "{}: rejected Announce of {} from participant {} (pid {}, {}): the role is held by "
        "participant {}; it is kept as a contender until that one is gone",
        owner_, role_key_name(key), to_string(r.writer.participant), a.pid, a.vendor,
        to_string(it->second.participant));
    list.push_back({r.writer.participant, a});
  } else {
    same->announce = a;
  }
  return false;
}

void Roster::refresh() {
  std::unique_lock lock(mutex_);
  if (contenders_.empty()) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_refresh_ < kRefreshPeriod) return;
  last_refresh_ = now;
  for (auto it = contenders_.begin(); it != contenders_.end();) {
    auto& held = held_[it->first];
    const bool gone = held.state == ParticipantState::kLeaving ||
                      held.state == ParticipantState::kFailed ||
                      !bus_.participant_alive(held.participant);
    // A contender that is itself gone or has left never takes over.
    auto& list = it->second;
    std::erase_if(list, [&](const Contender& c) {
      return c.announce.state == ParticipantState::kLeaving ||
             c.announce.state == ParticipantState::kFailed ||
             !bus_.participant_alive(c.participant);
    });
    if (gone && !list.empty()) {
      promote_locked(it->first, list.front());
      list.erase(list.begin());
    }
    it = list.empty() ? contenders_.erase(it) : std::next(it);
  }
}

void Roster::promote_locked(const RoleKey& key, const Contender& c) {
  auto& held = held_[key];
  spdlog::warn("{}: roster: {} is now participant {} (pid {}, {}); participant {} is gone", owner_,
               role_key_name(key), to_string(c.participant), c.announce.pid, c.announce.vendor,
               to_string(held.participant));
  held = {c.participant, c.announce.state};
}

std::optional<ParticipantId> Roster::holder_locked(const RoleKey& key) const {
  if (auto it = held_.find(key); it != held_.end()) return it->second.participant;
  return std::nullopt;
}

std::optional<ParticipantId> Roster::holder(const RoleKey& key) const {
  std::lock_guard lock(mutex_);
  return holder_locked(key);
}

bool Roster::holds(const RoleKey& key, const WriterId& writer) const {
  std::lock_guard lock(mutex_);
  const auto h = holder_locked(key);
  return h && writer.known() && *h == writer.participant;
}

bool Roster::is_member(const WriterId& writer) const {
  std::lock_guard lock(mutex_);
  if (!writer.known()) return false;
  for (const auto& [key, h] : held_)
    if (h.participant == writer.participant) return true;
  return false;
}

std::string Roster::describe_locked(const WriterId& writer) const {
  if (!writer.known()) return "an unidentified writer";
  const auto it = announced_.find(writer.participant);
  return "writer " + to_string(writer) + " (" +
         (it == announced_.end() ? std::string("announced nothing")
                                 : "announced " + role_key_name(it->second)) +
         ")";
}

std::string Roster::describe(const WriterId& writer) const {
  std::lock_guard lock(mutex_);
  return describe_locked(writer);
}

std::optional<std::string> Roster::check(const RoleKey& key, const WriterId& writer) const {
  std::lock_guard lock(mutex_);
  const auto h = holder_locked(key);
  if (h && writer.known() && *h == writer.participant) return std::nullopt;
  return "foreign writer: " + describe_locked(writer) + ", not the " + role_key_name(key) +
         (h ? " (participant " + to_string(*h) + ")" : std::string(" (not announced yet)"));
}

WriterCheck Roster::writers_of(Role role) const {
  return [this, role](std::uint16_t turbine_id, const WriterId& writer) {
    return check({role, role == Role::kAgent ? turbine_id : std::uint16_t{0}}, writer);
  };
}

}  // namespace farm::transport::lockstep
