#pragma once
// A fixture of the architecture test: a controller block that includes a DDS header.
#include <fastdds/dds/domain/DomainParticipant.hpp>
