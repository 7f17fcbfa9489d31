#pragma once
// Edits of a built or loaded scene before its run starts (LAMMPS' `replicate` and a velocity
// perturbation): a large system from a small developed one, and independent realizations of one
// state.
#include <cstdint>

#include "core/ChuteScene.hpp"
#include "core/EngineState.hpp"

namespace repose {

// The scene repeated kx x ky times over its periodic plane; the box grows to match. Copy (a, b)
// of a particle with gid g gets gid g + (a ky + b)(max gid + 1). Carried springs follow their
// pairs: a pair that met across the small box's periodic boundary meets across the copies'.
// Periodic image counts restart at zero.
void replicate(Scene& s, int kx, int ky);

// Adds independent random components, uniform in [-amplitude, amplitude], to the velocities of
// the flowing spheres (reproducible from the seed).
void add_velocity_noise(HostParticles& p, double amplitude, std::uint64_t seed);

// The state a new run starts from when the scene carries springs: its particles and springs at
// `step`, an empty ledger, and forces to be recomputed with the new run's settings.
EngineState start_state(const Scene& s, long step);

// The particles of `in` repeated kx x ky times over `box`, which grows to match (springs start
// at zero): a large dense pile from a settled small one, for the benchmarks.
inline HostParticles tiled(const HostParticles& in, Box& box, int kx, int ky) {
  Scene s;
  s.box = box;
  s.particles = in;
  replicate(s, kx, ky);
  box = s.box;
  return s.particles;
}

}  // namespace repose
