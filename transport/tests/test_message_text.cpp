// describe(), csv_header() and csv_row() (message_text.h): the text of every sample type, from
// the field list generated from farm.idl.
#include "transport/message_text.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <string>

namespace farm::transport {
namespace {

std::size_t columns(const std::string& csv_line) {
  // No test value below holds a comma inside a string.
  return static_cast<std::size_t>(std::count(csv_line.begin(), csv_line.end(), ',')) + 1;
}

TEST(MessageText, DescribesEveryFieldInIdlOrder) {
  EXPECT_EQ(describe(TurbineCommand{3, -7, 0.5, -0.25}),
            "TurbineCommand{turbine_id=3, step=-7, pitch_command_rad=0.5, "
            "torque_command_n_m=-0.25}");
  Stop s;
  s.run_id = "say \"hi\"";
  s.step = 12;
  s.reason_code = StopReason::kTimeout;
  EXPECT_EQ(describe(s), "Stop{run_id=\"say \"\"hi\"\"\", step=12, reason_code=2, reason=\"\"}");
}

TEST(MessageText, DoublesReadBackBitForBit) {
  const double third = 1.0 / 3.0;
  const TurbineTrim t{1, 2, third, std::numeric_limits<double>::infinity(), -0.0};
  EXPECT_EQ(csv_row(t), "1,2,0.33333333333333331,inf,-0");
  EXPECT_EQ(std::stod("0.33333333333333331"), third);
}

TEST(MessageText, ArraysAndNestedSamplesAreFlattenedWithTheirPath) {
  const std::string header = csv_header<StatusRecord>();
  EXPECT_EQ(header.rfind("block,step,count,statuses[0].turbine_id,statuses[0].step,", 0), 0u)
      << header;
  EXPECT_NE(header.find(",statuses[11].region"), std::string::npos) << header;
  EXPECT_EQ(columns(header), 3 + kStatusRecordTurbines * field_count<TurbineStatus>);
}

// Every type: one value per column, with the header's count.
TEST(MessageText, EveryTypeHasAsManyValuesAsColumns) {
  Messages::for_each([](auto type) {
    using T = typename decltype(type)::type;
    SCOPED_TRACE(std::string(Schema<T>::name));
    EXPECT_EQ(columns(csv_row(T{})), columns(csv_header<T>()));
    EXPECT_EQ(describe(T{}).rfind(std::string(Schema<T>::name) + "{", 0), 0u);
  });
}

}  // namespace
}  // namespace farm::transport
