#pragma once
// WakedWind: the wind at a rotor in a farm, the ambient (possibly turbulent) rotor-effective wind
// times the wake ratio r = U_rotor,waked / U_rotor,free that the wake coupling last computed.
// The ratio is held between wake steps; the owner of the shared ratio updates it.
#include <memory>

#include "core/signals/signal.h"

namespace farm::plant {

class WakedWind final : public core::Signal {
 public:
  WakedWind(core::SignalPtr ambient, std::shared_ptr<const double> ratio)
      : ambient_(std::move(ambient)), ratio_(std::move(ratio)) {}
  double at(double t_s) const override { return ambient_->at(t_s) * *ratio_; }

 private:
  core::SignalPtr ambient_;
  std::shared_ptr<const double> ratio_;
};

}  // namespace farm::plant
