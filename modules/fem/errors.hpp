#pragma once
#include "engine/errors.hpp"

namespace rb::fem {

/// A node with a non-finite position or velocity, or an element distorted beyond the
/// mesh-health limits: the engine's numerical stop (CLI exit code 3). The message names the
/// entity, where it is and the time.
using NumericalStop = rb::NumericalStop;

}  // namespace rb::fem
