#pragma once
// A homogeneous granular gas: N = 4 k^3 equal spheres (d = 1, m = 1) on an fcc lattice filling a
// cube at volume fraction phi, with Gaussian velocities of temperature T (T = m <v^2> / 3, zero
// total momentum, rescaled to T exactly). The lattice melts within a few collisions per particle.
// The test bed of the event-driven engine (Carnahan-Starling, Haff) and of the hard-sphere limit
// of the soft one.
#include <cstdint>

#include "core/Box.hpp"
#include "core/Particles.hpp"

namespace repose {

struct GasSpec {
  int cells = 10;        // k: fcc unit cells per side, N = 4 k^3
  double phi = 0.1;      // volume fraction
  double temperature = 1.0;
  std::uint64_t seed = 1;
  // Flat walls at z = 0 and z = L instead of periodicity in z (the soft-sphere engine is periodic
  // in x and y only): the lattice is then squeezed in z to keep half a diameter from each wall.
  bool walls = false;
};

struct Gas {
  Box box;  // a cube [0, L)^3; periodic in z only for engines that allow it
  HostParticles particles;
};

Gas build_gas(const GasSpec& spec);

}  // namespace repose
