#pragma once
// The error a run stops with when the numerics go wrong: it names the particle, the step and a cure.
#include <stdexcept>
#include <string>

namespace repose {

struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace repose
