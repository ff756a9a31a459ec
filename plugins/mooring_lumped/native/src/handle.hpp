// The opaque handle of lumped.h: a system, shared by the ABI's files.
#pragma once

#include "system.hpp"

struct lm_system {
    lumped::System system;
};
