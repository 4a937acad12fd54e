// Writer ids (writer_id.h) for every vendor pair: a sample comes with the GUID prefix of the
// participant that wrote it, the same one the writer's bus reports for itself, across vendors;
// and the roster (lockstep/roster.h) built from them: first announcer holds a role, a second is
// rejected and counted, a check names the foreign writer, a gone holder is taken over.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "transport/bus.h"
#include "transport/lockstep/roster.h"
#include "transport_test_support.h"

namespace farm::transport::testing {
namespace {

using lockstep::RejectionCounts;
using lockstep::RoleKey;
using lockstep::Roster;

class WriterIds : public ::testing::TestWithParam<Pair> {
 protected:
  DomainLease lease_ = lease_domain();
};

Announce plant_announce(const std::string& run_id) {
  Announce a;
  a.role = Role::kPlant;
  a.state = ParticipantState::kReady;
  a.run_id = run_id;
  return a;
}

TEST_P(WriterIds, ASampleNamesItsWritersParticipantAcrossVendors) {
  auto writer = make_bus(options(GetParam().publisher, lease_.id(), "writer"));
  auto reader = make_bus(options(GetParam().subscriber, lease_.id(), "reader"));
  EXPECT_NE(writer->local_participant(), reader->local_participant());
  EXPECT_TRUE(WriterId{writer->local_participant()}.known());
  reader->subscribe<TurbineCommand>();
  reader->subscribe<Announce>();
  writer->advertise<TurbineCommand>();
  writer->advertise<Announce>();
  ASSERT_TRUE(eventually([&] {
    return writer->matched_readers(Topic::kTurbineCommand) >= 1 &&
           reader->matched_writers(Topic::kAnnounce) >= 1;
  }));
  writer->publish(command(3));
  writer->publish(plant_announce("r"));
  std::vector<transport::Received<TurbineCommand>> commands;
  std::vector<transport::Received<Announce>> announces;
  ASSERT_TRUE(eventually([&] {
    reader->wait(std::chrono::milliseconds(20));
    reader->take_received_into(commands);
    reader->take_received_into(announces);
    return !commands.empty() && !announces.empty();
  }));
  EXPECT_EQ(commands[0].writer.participant, writer->local_participant())
      << to_string(commands[0].writer) << " vs " << to_string(writer->local_participant());
  EXPECT_EQ(announces[0].writer.participant, writer->local_participant());
  EXPECT_NE(commands[0].writer.entity, announces[0].writer.entity) << "two writers";
  EXPECT_TRUE(reader->participant_alive(writer->local_participant()));

  // The roster of the reader's process: the writer holds the plant's role.
  RejectionCounts counts;
  Roster roster("test", "r", *reader, counts);
  EXPECT_TRUE(roster.offer(announces[0]));
  EXPECT_FALSE(roster.check({Role::kPlant, 0}, commands[0].writer).has_value());
  const auto foreign = roster.check({Role::kAgent, 3}, commands[0].writer);
  ASSERT_TRUE(foreign.has_value());
  EXPECT_NE(foreign->find("foreign writer: writer " + to_string(writer->local_participant())),
            std::string::npos)
      << *foreign;
  EXPECT_NE(foreign->find("(announced plant)"), std::string::npos) << *foreign;
  EXPECT_NE(foreign->find("not announced yet"), std::string::npos) << *foreign;
}

INSTANTIATE_TEST_SUITE_P(Pairs, WriterIds, ::testing::ValuesIn(kVendorPairs),
                         [](const auto& info) { return pair_name(info.param); });

// In-process (the roster's rules do not depend on the vendor): the first announcer holds the
// role; a second is rejected and counted, and takes over once the first is gone.
TEST(Roster, FirstAnnouncerHoldsASecondWaitsUntilTheHolderIsGone) {
  const DomainLease lease = lease_domain();
  auto self = make_bus(options(Vendor::kInProcess, lease.id(), "self"));
  self->subscribe<Announce>();
  RejectionCounts counts;
  Roster roster("test", "r", *self, counts);
  auto first = make_bus(options(Vendor::kInProcess, lease.id(), "first"));
  auto second = make_bus(options(Vendor::kInProcess, lease.id(), "second"));
  first->publish(plant_announce("r"));
  second->publish(plant_announce("r"));
  auto other_run = plant_announce("another run");
  second->publish(other_run);
  std::vector<transport::Received<Announce>> in;
  self->take_received_into(in);
  ASSERT_EQ(in.size(), 3u);
  EXPECT_TRUE(roster.offer(in[0]));
  EXPECT_FALSE(roster.offer(in[1]));
  EXPECT_FALSE(roster.offer(in[2]));
  EXPECT_EQ(counts.foreign_writer, 1u) << "another run's announcement is not counted";
  EXPECT_EQ(roster.holder({Role::kPlant, 0}), first->local_participant());
  EXPECT_TRUE(roster.holds({Role::kPlant, 0}, in[0].writer));
  EXPECT_FALSE(roster.holds({Role::kPlant, 0}, in[1].writer));
  EXPECT_FALSE(roster.has_conductor());
  // While the holder is there, the contender waits.
  roster.refresh();
  EXPECT_EQ(roster.holder({Role::kPlant, 0}), first->local_participant());
  first.reset();
  ASSERT_TRUE(eventually([&] {
    roster.refresh();
    return roster.holder({Role::kPlant, 0}) == second->local_participant();
  }));
}

}  // namespace
}  // namespace farm::transport::testing
