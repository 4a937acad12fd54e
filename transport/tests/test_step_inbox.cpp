// StepInbox (transport/lockstep/step_inbox.h): a step is handed out whole in farm order once
// every expected turbine's sample is in; a sample for an unknown turbine, for a step already
// handed out, a second one for a filled (turbine, step) or one the validator refuses is
// rejected, counted under its cause, and never takes the expected sample's place.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "transport/lockstep/step_inbox.h"

using namespace farm;
using transport::TurbineCommand;
using transport::lockstep::RejectionCounts;
using transport::lockstep::StepInbox;

namespace {

// Farm order 12, 11, 13 (not sorted, not the ids' order); 14 is in the run but another
// participant's.
const std::vector<std::uint16_t> kExpected = {12, 11, 13};
const std::vector<std::uint16_t> kKnown = {11, 12, 13, 14};

TurbineCommand command(std::uint16_t id, std::int64_t step, double torque = 1.0e4) {
  return {id, step, 0.01 * id, torque};
}

StepInbox<TurbineCommand> inbox(RejectionCounts& counts) {
  return {"test", kExpected, kKnown, transport::lockstep::check_command, counts};
}

void fill(StepInbox<TurbineCommand>& in, std::int64_t step) {
  for (auto id : kExpected) in.offer(command(id, step));
}

bool zero(const RejectionCounts& c) {
  return c.total() == 0;
}

}  // namespace

TEST(StepInbox, AcceptsSamplesOfTheCurrentAndLaterStepsAndHandsThemOutInFarmOrder) {
  RejectionCounts counts;
  auto in = inbox(counts);
  EXPECT_EQ(in.next_step(), 0);
  in.offer(command(13, 0, 3.0));
  in.offer(command(11, 0, 1.0));
  in.offer(command(12, 1, 20.0));  // a later step is filed too
  EXPECT_FALSE(in.complete(0));
  EXPECT_EQ(in.missing(0), (std::vector<std::uint16_t>{12}));
  EXPECT_TRUE(in.has(0, 11));
  EXPECT_FALSE(in.has(0, 12));
  in.offer(command(12, 0, 2.0));
  ASSERT_TRUE(in.complete(0));
  const auto step0 = in.take(0);
  ASSERT_EQ(step0.size(), 3u);
  EXPECT_EQ(step0[0], command(12, 0, 2.0));
  EXPECT_EQ(step0[1], command(11, 0, 1.0));
  EXPECT_EQ(step0[2], command(13, 0, 3.0));
  EXPECT_EQ(in.next_step(), 1);
  EXPECT_EQ(in.missing(1), (std::vector<std::uint16_t>{11, 13}));
  // Another participant's turbine is ignored, not counted.
  in.offer(command(14, 1));
  EXPECT_TRUE(zero(counts));
}

// Once step k is handed out, a sample for k (or earlier) is from the past: rejected and counted,
// even for the turbine whose slot it would have had, and nothing of it is filed.
TEST(StepInbox, RejectsSamplesForAStepAlreadyHandedOut) {
  RejectionCounts counts;
  auto in = inbox(counts);
  fill(in, 0);
  fill(in, 1);
  in.take(0);
  in.take(1);
  ASSERT_EQ(in.next_step(), 2);
  in.offer(command(11, 1));  // the step just handed out
  EXPECT_EQ(counts.past_step, 1u);
  in.offer(command(12, 0));  // an older one
  EXPECT_EQ(counts.past_step, 2u);
  EXPECT_EQ(counts.total(), 2u);
  EXPECT_TRUE(in.missing(2) == kExpected);  // step 2: nothing yet, nothing misfiled
  in.offer(command(11, 2));                 // the current step is accepted
  EXPECT_EQ(counts.total(), 2u);
  EXPECT_TRUE(in.has(2, 11));
  // reject_before: what is filed for the skipped steps, and what comes for them, is past.
  in.offer(command(12, 3));
  in.offer(command(13, 4));
  in.reject_before(4, "held reference");
  EXPECT_EQ(counts.past_step, 4u);  // step 2's 11 and step 3's 12
  EXPECT_EQ(in.next_step(), 4);
  in.offer(command(13, 3));
  EXPECT_EQ(counts.past_step, 5u);
  EXPECT_TRUE(in.has(4, 13));
  EXPECT_EQ(counts.total(), counts.past_step);
}

// Real time: a sample after its step's deadline is late, counted there, not rejected.
TEST(StepInbox, RealTimeCountsPastSamplesAsLate) {
  RejectionCounts counts;
  auto in = inbox(counts);
  std::uint32_t late = 0;
  in.count_past_as_late(&late);
  in.offer(command(11, 0));
  const auto got = in.take_available(0);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_FALSE(got[0].has_value());
  EXPECT_EQ(got[1], command(11, 0));
  in.offer(command(12, 0));
  EXPECT_EQ(late, 1u);
  EXPECT_TRUE(zero(counts));
}

// A second sample for a filled (turbine, step) is rejected; the first stays the one handed out.
TEST(StepInbox, RejectsDuplicatesAndKeepsTheFirst) {
  RejectionCounts counts;
  auto in = inbox(counts);
  in.offer(command(11, 5, 1.0));
  in.offer(command(11, 5, 1.0));  // even an identical one
  in.offer(command(11, 5, 99.0));
  EXPECT_EQ(counts.duplicate, 2u);
  EXPECT_EQ(counts.total(), 2u);
  in.offer(command(12, 5));
  in.offer(command(13, 5));
  in.skip_to(5);
  ASSERT_TRUE(in.complete(5));
  EXPECT_EQ(in.take(5)[1].torque_command_n_m, 1.0);
}

// Each cause has its own counter; a refused sample does not fill its slot.
TEST(StepInbox, CountsEachRejectionUnderItsCause) {
  RejectionCounts counts;
  auto in = inbox(counts);
  in.offer(command(99, 0));  // not in the run
  in.offer(command(7, 0));
  in.offer(command(11, 0, std::numeric_limits<double>::quiet_NaN()));
  in.offer(command(12, 0, std::numeric_limits<double>::infinity()));
  EXPECT_EQ(counts.unknown_turbine, 2u);
  EXPECT_EQ(counts.non_finite, 2u);
  EXPECT_FALSE(in.has(0, 11));
  EXPECT_FALSE(in.has(0, 12));
  fill(in, 0);  // the valid ones take the slots
  EXPECT_TRUE(in.complete(0));
  in.take(0);
  in.offer(command(13, 0));  // past
  in.offer(command(13, 1));
  in.offer(command(13, 1));  // duplicate
  EXPECT_EQ(counts.past_step, 1u);
  EXPECT_EQ(counts.duplicate, 1u);
  EXPECT_EQ(counts.out_of_range, 0u);

  // Out of range, from the references' validator (a negative power reference).
  StepInbox<transport::FarmReference> refs("test", kExpected, kKnown,
                                           transport::lockstep::check_reference, counts);
  transport::FarmReference r{11, 0, 3, -1.0, 1.0e6, 1};
  refs.offer(r);
  EXPECT_EQ(counts.out_of_range, 1u);
  EXPECT_FALSE(refs.has(3, 11));  // filed by its effective step: refused, not there
  r.power_reference_w = 5.0e6;
  refs.offer(r);
  EXPECT_TRUE(refs.has(3, 11));

  EXPECT_EQ(counts.total(), 7u);
  transport::ParticipantReport report;
  counts.add_to(report);
  EXPECT_EQ(report.rejected_unknown_turbine, 2u);
  EXPECT_EQ(report.rejected_non_finite, 2u);
  EXPECT_EQ(report.rejected_past_step, 1u);
  EXPECT_EQ(report.rejected_duplicate, 1u);
  EXPECT_EQ(report.rejected_out_of_range, 1u);
}
