#include "parallel/GatherState.hpp"

namespace repose {

EngineState gather_state(const EngineState& local, MPI_Comm comm) {
  EngineState all;
  all.particles = gather_particles(local.particles, comm);
  all.step = local.step;
  all.builds = local.builds;
  all.dissipated = allgather(local.dissipated, comm);
  all.elastic = allgather(local.elastic, comm);
  all.contacts = allgather(local.contacts, comm);
  all.max_overlap = allgather(local.max_overlap, comm);
  all.wall_shear = allgather(local.wall_shear, comm);
  all.history_pairs = allgather(local.history_pairs, comm);
  all.history_shear = allgather(local.history_shear, comm);
  return all;
}

}  // namespace repose
