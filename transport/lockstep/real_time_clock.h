#pragma once
// RealTimeClock: the wall-clock schedule of a real-time run. Step k begins at
//   t_k = t_0 + k dt,   t_0 = Start.start_wall_ns (ns since the Unix epoch, UTC)
// The start is given in the system clock so that every host of the run agrees on it (to within
// their clock synchronisation, NTP: about a millisecond, against a 50 ms step); it is converted
// once to the monotonic clock, so a clock step during the run moves no deadline.
#include <chrono>
#include <cstdint>

#include "transport/bus.h"

namespace farm::transport::lockstep {

class RealTimeClock {
 public:
  using Steady = std::chrono::steady_clock;

  RealTimeClock(std::int64_t start_wall_ns, std::int64_t dt_ns) : dt_(dt_ns) {
    const auto wall_now = std::chrono::system_clock::now().time_since_epoch();
    const auto steady_now = Steady::now();
    t0_ = steady_now + (std::chrono::nanoseconds(start_wall_ns) -
                        std::chrono::duration_cast<std::chrono::nanoseconds>(wall_now));
  }
  explicit RealTimeClock(const transport::Start& start)
      : RealTimeClock(start.start_wall_ns, start.dt_ns) {}

  // t_k on the monotonic clock.
  Steady::time_point step_begin(long k) const { return t0_ + k * dt_; }
  // The step whose interval [t_k, t_k+1) holds now (negative before t_0).
  long current_step() const {
    const auto since = Steady::now() - t0_;
    const long k = static_cast<long>(since / dt_);
    return since < std::chrono::nanoseconds(0) && since % dt_ != std::chrono::nanoseconds(0) ? k - 1
                                                                                             : k;
  }
  std::chrono::nanoseconds dt() const { return dt_; }

  // The Start's t_0 for a run whose step 0 begins `lead` from now.
  static std::int64_t start_in(std::chrono::nanoseconds lead) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch() + lead)
        .count();
  }

 private:
  std::chrono::nanoseconds dt_;
  Steady::time_point t0_;
};

}  // namespace farm::transport::lockstep
