#pragma once
// A fixture of the architecture test: a role that reaches into the command line.
#include "farmsim/lib/results.h"
