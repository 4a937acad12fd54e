#pragma once
// The farm scenario moved to scenario/farm_scenario.h; this forwarding header keeps the
// closed-loop acceptance suite (tests/closed_loop) building until its include is updated.
#include "scenario/farm_scenario.h"
