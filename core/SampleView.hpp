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
  RankGroup ranks;  // under MPI: the ranks that share this sample, for observers that share it out
  // true: every particle of the scene (one process, or gathered on every rank). false (local_view
  // under MPI): this rank's own particles [0, p.n) and their ghosts after them, with the rows of
  // its own particles; an observer then routes what it needs (parallel/RankShare.hpp).
  bool whole = true;
};

template <class Space>
class SampleSource {
 public:
  virtual ~SampleSource() = default;
  // Valid after Engine::run(steps, true): the forces are those of the last step.
  virtual SampleView<Space> sample_view() = 0;
  // The same without a gather: under MPI this rank's part (SampleView::whole false); on one
  // process the whole scene.
  virtual SampleView<Space> local_view() { return sample_view(); }
};

}  // namespace repose
