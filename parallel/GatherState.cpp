#include "parallel/GatherState.hpp"

#include <cstdint>
#include <vector>

#include "core/ViewIO.hpp"

namespace repose {

HostParticles gather_particles(const HostParticles& local, MPI_Comm comm) {
  int n = local.n;
  MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_INT, MPI_SUM, comm);
  HostParticles all(n);
  HostParticles& mine = const_cast<HostParticles&>(local);  // for_each_field visits by reference only
  std::vector<std::vector<double>> fields;
  mine.for_each_field([&](auto& view) { fields.push_back(allgather(to_vector(first_rows(view, local.n)), comm)); });
  std::size_t k = 0;
  all.for_each_field([&](auto& view) { from_vector(view, fields[k++], "gathered particles"); });
  return all;
}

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
