#pragma once
#include <stdexcept>

namespace rb::fem {

/// The run cannot go on for a numerical reason: a node with a non-finite position or velocity,
/// or an element distorted beyond the mesh-health limits. The message names the entity, where it
/// is and the time. (Becomes rb::NumericalStop, CLI exit code 3, once the engine provides it.)
class NumericalStop : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rb::fem
