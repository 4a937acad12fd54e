// ParticipantSlots (farmsim/lib/cosim/launcher.h): the fixed DDS participant indices of a run's
// processes. Every process gets its own index inside the probed range; an agent announces
// itself to the three hubs and to the indices left below the agents for participants started
// elsewhere, and to no agent's; the range always leaves two indices to spare.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>

#include "farmsim/lib/cosim/launcher.h"
#include "transport/bus.h"

namespace farm::sim {
namespace {

struct Case {
  std::size_t turbines;
  int observers;
};

class ParticipantSlotsOf : public ::testing::TestWithParam<Case> {};

TEST_P(ParticipantSlotsOf, EveryProcessHasItsOwnIndexAndAgentsAnnounceToNoAgent) {
  const auto [turbines, observers] = GetParam();
  const ParticipantSlots s = participant_slots(turbines, observers);
  const int range = s.participants_per_host;
  EXPECT_GE(range, transport::kDefaultParticipantsPerHost);
  EXPECT_LE(range, transport::kMaxParticipantsPerHost);

  std::set<int> taken = {s.recorder(), s.plant(), s.farm_controller()};
  std::set<int> agents;
  for (std::size_t k = 0; k < turbines; ++k) agents.insert(s.agent(k));
  EXPECT_EQ(agents.size(), turbines);
  taken.insert(agents.begin(), agents.end());
  EXPECT_EQ(taken.size(), turbines + 3) << "two processes share an index";
  EXPECT_GE(*taken.begin(), 0);
  EXPECT_LT(*taken.rbegin(), range) << "an index outside the probed range";

  // Below the lowest agent: room for every observer and two more started elsewhere.
  EXPECT_EQ(s.outside(), *agents.begin());
  EXPECT_GE(s.outside(), observers + 2);

  const auto to = s.agent_announce_to();
  const std::set<int> announced(to.begin(), to.end());
  EXPECT_EQ(announced.size(), to.size()) << "an index listed twice";
  for (int i : {s.recorder(), s.plant(), s.farm_controller()})
    EXPECT_TRUE(announced.count(i)) << "hub " << i << " not announced to";
  for (int i = 0; i < s.outside(); ++i)
    EXPECT_TRUE(announced.count(i)) << "index " << i << " of the outside participants";
  for (int i : agents) EXPECT_FALSE(announced.count(i)) << "agent index " << i << " announced to";
}

INSTANTIATE_TEST_SUITE_P(Farms, ParticipantSlotsOf,
                         ::testing::Values(Case{1, 0}, Case{5, 1}, Case{27, 0}, Case{30, 2},
                                           Case{100, 0}, Case{100, 3}, Case{115, 0}),
                         [](const auto& info) {
                           return std::to_string(info.param.turbines) + "Turbines" +
                                  std::to_string(info.param.observers) + "Observers";
                         });

TEST(ParticipantSlots, AHundredTurbinesAnnounceToFiveIndicesNotAHundredAndFive) {
  const ParticipantSlots s = participant_slots(100, 0);
  EXPECT_EQ(s.participants_per_host, 105);
  EXPECT_EQ(s.recorder(), 104);
  EXPECT_EQ(s.agent(99), 2);
  EXPECT_EQ(s.agent_announce_to().size(), 5u) << "three hubs and indices 0 and 1";
}

TEST(ParticipantSlots, AFarmTooLargeForOneHostIsRefusedWithTheLimit) {
  try {
    (void)participant_slots(118, 0);
    FAIL() << "118 turbines fitted in 120 indices";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at most 117 turbines (this farm has 118)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace farm::sim
