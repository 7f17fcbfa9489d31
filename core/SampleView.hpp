#pragma once
// What the analysis stage sees of an engine at a sample: the particle state and the contacts
// where they live (host or device memory), with every contact's force from the last step.
// An engine on execution space Space offers it through SampleSource<Space>; the analysis stage,
// built for the same space, asks for it (analysis/Analysis.hpp).
#include "core/Box.hpp"
#include "core/ContactLoop.hpp"
#include "core/NeighborList.hpp"
#include "core/Particles.hpp"
#include "parallel/RankShare.hpp"
#include "physics/Gravity.hpp"

namespace repose {

template <class Space>
struct SampleView {
  Particles<Space> p;
  NeighborList<Space> list;    // rows: neighbours of i; stats.pair_force holds their forces
  ContactStats<Space> stats;
  Box box;
  Gravity gravity;
  long step = 0;
  double time = 0;
  RankGroup ranks;  // under MPI: every rank holding this (whole) sample, for observers that share it out
};

template <class Space>
class SampleSource {
 public:
  virtual ~SampleSource() = default;
  // Valid after Engine::run(steps, true): the forces are those of the last step.
  virtual SampleView<Space> sample_view() = 0;
  // The same for observers that read the particles only: under MPI its gathered rows are empty
  // (every count 0), which saves gathering them (the bulk of a gather).
  virtual SampleView<Space> particle_view() { return sample_view(); }
};

}  // namespace repose
