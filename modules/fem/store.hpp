#pragma once
// The FEM module's stores are the scene's (engine/stores.hpp), so that a coupling module can
// reach nodes and elements without calling this module.
#include "engine/stores.hpp"

namespace rb::fem {

using NodeStore = FemNodeStore;
using ElementStore = FemElementStore;

}  // namespace rb::fem
