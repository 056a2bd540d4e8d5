#pragma once
#include <stdexcept>
#include <string>

namespace rb {

/// Bad input: a case key is missing, unknown, out of range or describes impossible geometry.
/// The message names the key path, the value and the fix. The CLI exits with code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The run cannot go on for a numerical reason (NaN, energy blow-up, a distorted element).
/// Everything written so far is kept. The CLI exits with code 3.
class NumericalStop : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitInput = 2;
inline constexpr int kExitNumerical = 3;
inline constexpr int kExitInterrupted = 4;  // stopped by SIGINT/SIGTERM, output kept

}  // namespace rb
