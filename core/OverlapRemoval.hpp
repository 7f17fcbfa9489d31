#pragma once
// Soft to hard: a soft-sphere state has small overlaps that hard spheres may not have. Each
// overlapping pair is pushed apart along its normal to exact contact (plus a margin of 1e-12 of
// the diameter), the two spheres sharing the displacement in inverse proportion to their masses
// (their centre of mass stays put); a frozen partner or a wall does not move. Velocities and
// spins are untouched, so momenta and kinetic energy are exactly conserved; the elastic energy of
// the overlaps disappears and the potential energy changes by m g . dx: both are reported.
// Sweeps repeat until no pair overlaps (a dense pile may need a few).
#include <vector>

#include "core/Box.hpp"
#include "core/Particles.hpp"
#include "physics/PlaneWall.hpp"

namespace repose {

struct OverlapRemovalReport {
  int pairs = 0;              // overlapping pairs (and wall contacts) found in the first sweep
  int sweeps = 0;
  double max_overlap = 0;     // largest overlap found, / diameter
  double max_displacement = 0;  // largest distance a sphere moved, / diameter
};

// Throws NumericalError if overlaps remain after `max_sweeps` sweeps.
OverlapRemovalReport remove_overlaps(HostParticles& p, const Box& box, bool periodic_z,
                                     const std::vector<PlaneWall>& walls, int max_sweeps = 200);

}  // namespace repose
