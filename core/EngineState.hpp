#pragma once
// Everything an engine needs, beyond its setup, to continue a run bit for bit: the particles with
// their forces (computed with the half-step velocities, so they cannot be recomputed), the
// contact history keyed by global ids, the per-particle ledger, and the step and build counters.
#include <cstdint>
#include <vector>

#include "core/Particles.hpp"

namespace repose {

struct EngineState {
  HostParticles particles;
  long step = 0;
  int builds = 0;  // neighbour builds so far (the spatial sort's schedule)
  // Per particle, in the particles' order: dissipated (n x 3), elastic (n x 2), contacts (n x 3),
  // max_overlap (n), wall springs (n x max_walls x 3).
  std::vector<double> dissipated, elastic, contacts, max_overlap, wall_shear;
  // Contact history: one entry per neighbour row with a non-zero spring: (gid of the row's
  // particle, gid of its partner) and the spring.
  std::vector<std::int64_t> history_pairs;
  std::vector<double> history_shear;
  // Event-driven engine: each particle's last collision time (the TC model) and the cell grid
  // along z ({z_lo, z_cells}); empty for the soft-sphere engine.
  std::vector<double> last_collision, grid;
  // Hybrid engine: its phase and monitor (HybridEngine::state); empty otherwise.
  std::vector<double> hybrid;
  // false: the particles' forces are not this run's (a new run started from another run's state,
  // with other settings); the soft-sphere engine recomputes them before the first step.
  bool forces_current = true;
};

}  // namespace repose
