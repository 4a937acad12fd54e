#pragma once
// Roster: who holds which role of a run, as one participant learns it from the run's Announce
// samples and their writers (writer_id.h), and the writer checks every input uses
// (docs/protocol.md, "Who may write what"; docs/security.md).
//
// A role is (Role, turbine): (kAgent, i) for turbine i's agent, (role, 0) for the plant, the
// farm controller and the recorder, which is the run's conductor. Rules:
//  * the first participant to announce a role for this run holds it; its later announcements
//    (JOINING, READY, LEAVING, the real-time plant's heartbeat) are accepted;
//  * a second participant announcing a role already held is rejected (counted as
//    kForeignWriter, logged with both prefixes) and kept as a contender. It takes the role over
//    only once the holder is gone: it announced LEAVING or FAILED, or discovery no longer knows
//    it (Bus::participant_alive; a killed process is forgotten when its lease runs out). That is
//    how a real-time agent or farm controller restarted after a crash gets its turbine back;
//  * on a secured bus (BusOptions::security, DDS Security), a role is taken only by the identity
//    that names it: an announcement from a participant whose GUID does not derive from the
//    role's identity (security/identity.h: "agent_3" for (kAgent, 3)) is rejected (counted as
//    kForeignWriter, logged once with its prefix and the identity's), and the participant never
//    holds nor contends for that role;
//  * observers (kObserver) hold no role: every one is passed on;
//  * announcements of another run (run_id) are ignored, not counted.
// A sample of role R must then come from a writer of R's holder (same GUID prefix): check() and
// writers_of() say so or say why not. A participant that announced a role has not yet been
// learnt about fails the check, so every participant waits in its join until it knows the
// holders of what it reads (Participant::join's RoleNeed).
//
// Trust: the GUID prefix is not authenticated without DDS Security (writer_id.h). A plain
// roster stops a participant that joins the domain after the genuine holders announced from
// being taken for one of them; one that announces a role before its genuine holder does is
// taken for it here, and the genuine one is rejected (the run then times out, naming what is
// missing). With DDS Security the handshake binds each GUID to a certificate of the run's
// identity CA, and no one but the role's identity can take the role, first or not.
//
// Thread safety: every member may be called from any thread.
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "transport/bus.h"
#include "transport/lockstep/step_inbox.h"
#include "transport/security/identity.h"

namespace farm::transport::lockstep {

struct RoleKey {
  Role role = Role::kPlant;
  std::uint16_t turbine_id = 0;  // the agent's turbine; 0 for the other roles
  auto operator<=>(const RoleKey&) const = default;
};

// "plant", "agent of turbine 3", "recorder (conductor)".
std::string role_key_name(const RoleKey& key);

class Roster {
 public:
  // `owner` heads the log lines ("plant", "agent of turbine 3"); rejections go to `counts`.
  Roster(std::string owner, std::string run_id, const Bus& bus, RejectionCounts& counts);

  // Files one announcement; true if it is the holder's (or an observer's): what the role code
  // may act on.
  bool offer(const Received<Announce>& a);
  // Lets contenders take over from holders that are gone (see the header comment). Asks
  // discovery at most every 500 ms; cheap otherwise.
  void refresh();

  std::optional<ParticipantId> holder(const RoleKey& key) const;
  bool holds(const RoleKey& key, const WriterId& writer) const;
  // Whether `writer`'s participant holds any role of the run.
  bool is_member(const WriterId& writer) const;
  bool has_conductor() const { return holder({Role::kRecorder, 0}).has_value(); }
  bool is_conductor(const WriterId& writer) const { return holds({Role::kRecorder, 0}, writer); }

  // "0110a3f2.5e000000.01000000:00000103 (announced agent of turbine 3)" or
  // "... (announced nothing)": a writer in a message.
  std::string describe(const WriterId& writer) const;
  // Nothing if `writer` belongs to the holder of `key`, else why not.
  std::optional<std::string> check(const RoleKey& key, const WriterId& writer) const;
  // The writer check of an inbox whose samples come from `role` (an agent's: of the sample's
  // turbine).
  WriterCheck writers_of(Role role) const;

 private:
  struct Holding {
    ParticipantId participant{};
    ParticipantState state = ParticipantState::kJoining;
  };
  struct Contender {
    ParticipantId participant{};
    Announce announce;
  };
  std::optional<ParticipantId> holder_locked(const RoleKey& key) const;
  std::string describe_locked(const WriterId& writer) const;
  void promote_locked(const RoleKey& key, const Contender& c);
  // Secured runs: whether `participant`'s GUID derives from the identity of `key`'s role.
  bool identity_names_locked(const RoleKey& key, const ParticipantId& participant);

  const std::string owner_;
  const std::string run_id_;
  const Bus& bus_;
  const bool secured_;  // a DDS bus with DDS Security: roles are bound to identities
  mutable std::mutex mutex_;
  RejectionCounts& counts_;  // guarded by mutex_ (the owner reads it after the run)
  std::map<RoleKey, Holding> held_;
  std::map<RoleKey, std::vector<Contender>> contenders_;  // in announcement order
  std::map<ParticipantId, RoleKey> announced_;            // the last role each participant claimed
  std::chrono::steady_clock::time_point last_refresh_{};
  std::map<RoleKey, IdentityGuidHeads> identity_heads_;
  std::set<std::pair<ParticipantId, RoleKey>> impostors_;  // logged once each
};

}  // namespace farm::transport::lockstep
