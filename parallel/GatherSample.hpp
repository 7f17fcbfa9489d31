#pragma once
// Under MPI the analysis stage sees the whole scene on every rank: every rank's particles, their
// neighbour rows (partners renumbered into the gathered order) and the contact forces the last
// step recorded, gathered from all ranks in rank order. Each rank then runs the same observers on
// the same data, so their results (and the collective writes of them) agree; rank 0's are written.
// O(N) memory and work per rank and sample: fine to about 10^6 particles; beyond that the
// observers should reduce across ranks instead (docs/scaling.md).
#include <mpi.h>

#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/SampleView.hpp"
#include "parallel/GatherState.hpp"

namespace repose {

template <class Space>
SampleView<Space> gather_sample(const SampleView<Space>& local, MPI_Comm comm) {
  using Host = Kokkos::HostSpace;
  const int n = local.p.n;
  HostParticles mine(n);
  deep_copy_particles(mine, local.p);
  const HostParticles all = gather_particles(mine, comm);
  // This rank's rows, flattened: counts, partners' gids, and the 5 recorded values per entry.
  const auto count = Kokkos::create_mirror_view_and_copy(Host(), local.list.count);
  const auto neigh = Kokkos::create_mirror_view_and_copy(Host(), local.list.neigh);
  const auto gid = Kokkos::create_mirror_view_and_copy(Host(), local.p.gid);  // ghosts included
  const auto pf = Kokkos::create_mirror_view_and_copy(Host(), local.stats.pair_force);
  const bool recorded = int(pf.extent(0)) >= n && pf.extent(1) >= neigh.extent(1);
  std::vector<int> counts(n);
  std::vector<std::int64_t> partners;
  std::vector<double> forces;
  for (int i = 0; i < n; ++i) {
    counts[i] = count(i);
    for (int k = 0; k < count(i); ++k) {
      partners.push_back(gid(neigh(i, k)));
      for (int c = 0; c < 5; ++c) forces.push_back(recorded ? pf(i, k, c) : 0.0);
    }
  }
  const auto all_counts = allgather(counts, comm);
  const auto all_partners = allgather(partners, comm);
  const auto all_forces = allgather(forces, comm);
  std::unordered_map<std::int64_t, int> index;
  for (int i = 0; i < all.n; ++i) index[all.gid(i)] = i;
  const int width = std::max(1, *std::max_element(all_counts.begin(), all_counts.end()));

  SampleView<Space> out = local;
  deep_copy_particles(out.p, all);
  using Count = decltype(out.list.count);
  using Neigh = decltype(out.list.neigh);
  using Forces = decltype(out.stats.pair_force);
  out.list.count = Count("gathered_count", all.n);
  out.list.neigh = Neigh("gathered_neigh", all.n, width);
  out.stats.pair_force = Forces("gathered_pair_force", all.n, width);
  auto hc = Kokkos::create_mirror_view(out.list.count);
  auto hn = Kokkos::create_mirror_view(out.list.neigh);
  auto hf = Kokkos::create_mirror_view(out.stats.pair_force);
  std::size_t e = 0;
  for (int i = 0; i < all.n; ++i) {
    hc(i) = all_counts[i];
    for (int k = 0; k < all_counts[i]; ++k, ++e) {
      hn(i, k) = index.at(all_partners[e]);
      for (int c = 0; c < 5; ++c) hf(i, k, c) = all_forces[5 * e + c];
    }
  }
  Kokkos::deep_copy(out.list.count, hc);
  Kokkos::deep_copy(out.list.neigh, hn);
  Kokkos::deep_copy(out.stats.pair_force, hf);
  return out;
}

}  // namespace repose
