#pragma once
// Gravity of magnitude g tilted by theta about the y axis: g (sin theta, 0, -cos theta), as LAMMPS
// `fix gravity g chute theta`. The flow runs down +x. It can be changed during a run (the sweep).
#include <cmath>
#include "core/Vec3.hpp"
#include "physics/Restitution.hpp"

namespace repose {

struct Gravity {
  double g = 1.0;
  double theta_deg = 0.0;
  Vec3 vector() const {
    const double t = theta_deg * pi / 180.0;
    return {g * std::sin(t), 0.0, -g * std::cos(t)};
  }
};

}  // namespace repose
