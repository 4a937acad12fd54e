#pragma once
// The three adapters behind make_bus() (bus.cpp). Options are already validated.
#include <memory>

#include "transport/bus.h"

namespace farm::transport::detail {

std::unique_ptr<Bus> make_inprocess_bus(const BusOptions& options);
std::unique_ptr<Bus> make_fast_bus(const BusOptions& options);
std::unique_ptr<Bus> make_cyclone_bus(const BusOptions& options);

}  // namespace farm::transport::detail
