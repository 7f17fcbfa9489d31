#pragma once
// The analysis stage's whole-scene sample under MPI: every rank's particles, their neighbour rows
// (partners renumbered into the gathered order) and the contact forces the last step recorded,
// gathered from all ranks in rank order. Each rank then runs the same observers on the same data,
// or each its share of it (parallel/RankShare.hpp) with every sum taken over the ranks, so their
// results (and the collective writes of them) agree; rank 0's are written.
// The gather itself is O(N) memory and work per rank and sample, so the analysis stage asks for it
// only once at its start and at the samples of observers that need the whole scene (network
// snapshots); the others route their shares or sum over the ranks (SampleSource::local_view,
// docs/scaling.md).
#include <mpi.h>

#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/SampleView.hpp"
#include "parallel/GatherState.hpp"

namespace repose {

// Gathers a sample, keeping every buffer (host vectors, the gathered Views) for the next one:
// allocating them afresh per sample (tens of MB at N = 32000, zeroed and faulted in page by
// page) cost more than all the observers together (docs/scaling.md).
template <class Space>
class SampleGather {
 public:
  SampleView<Space> operator()(const SampleView<Space>& local, MPI_Comm comm) {
    gather_particles_into(local.p, comm, all_, particle_buffers_);
    flatten_rows(local);
    allgather_into(counts_, all_counts_, comm);
    allgather_into(partners_, all_partners_, comm);
    allgather_into(forces_, all_forces_, comm);
    index_gids();
    SampleView<Space> out = local;
    out.ranks.comm = comm;
    MPI_Comm_rank(comm, &out.ranks.rank);
    MPI_Comm_size(comm, &out.ranks.size);
    deep_copy_particles(gathered_, all_);
    out.p = gathered_;
    fill_rows(out);
    return out;
  }

 private:
  HostParticles all_;
  Particles<Space> gathered_;
  ParticleGatherBuffers particle_buffers_;
  std::vector<int> counts_, all_counts_;
  std::vector<std::int64_t> partners_, all_partners_;
  std::vector<double> forces_, all_forces_;  // the 5 recorded values per row entry
  std::vector<int> row_of_gid_;
  decltype(NeighborList<Space>::count) count_;
  decltype(NeighborList<Space>::neigh) neigh_;
  decltype(ContactStats<Space>::pair_force) pair_force_;

  // This rank's rows, flattened: counts, partners' gids, and the recorded values.
  void flatten_rows(const SampleView<Space>& local) {
    const int n = local.p.n;
    const auto count = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), local.list.count);
    const auto neigh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), local.list.neigh);
    const auto gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), local.p.gid);  // ghosts included
    const auto pf = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), local.stats.pair_force);
    const bool recorded = int(pf.extent(0)) >= n && pf.extent(1) >= neigh.extent(1);
    counts_.assign(count.data(), count.data() + n);
    partners_.clear();
    forces_.clear();
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < count(i); ++k) {
        partners_.push_back(gid(neigh(i, k)));
        for (int c = 0; c < 5; ++c) forces_.push_back(recorded ? pf(i, k, c) : 0.0);
      }
  }

  // The gathered row of every gid (the analysis stage requires ids below 4 N + 1024: ItemIndex).
  void index_gids() {
    std::int64_t max_gid = 0;
    for (int i = 0; i < all_.n; ++i) max_gid = std::max(max_gid, all_.gid(i));
    if (max_gid > 4 * std::int64_t(all_.n) + 1024)
      throw std::runtime_error("analysis: particle ids up to " + std::to_string(max_gid) + " for " +
                               std::to_string(all_.n) + " particles are too sparse; renumber them 1..N");
    row_of_gid_.assign(std::size_t(max_gid) + 1, -1);
    for (int i = 0; i < all_.n; ++i) row_of_gid_[std::size_t(all_.gid(i))] = i;
  }

  // The gathered rows into Views kept from sample to sample (entries past a row's count unused).
  void fill_rows(SampleView<Space>& out) {
    const int n = all_.n;
    const int width = std::max(1, *std::max_element(all_counts_.begin(), all_counts_.end()));
    if (int(count_.extent(0)) != n || int(neigh_.extent(1)) < width) {
      const auto no_init = Kokkos::view_alloc(Kokkos::WithoutInitializing, std::string("gathered_rows"));
      count_ = decltype(count_)(no_init, n);
      neigh_ = decltype(neigh_)(no_init, n, width);
      pair_force_ = decltype(pair_force_)(no_init, n, width);
    }
    auto hc = Kokkos::create_mirror_view(count_);
    auto hn = Kokkos::create_mirror_view(neigh_);
    auto hf = Kokkos::create_mirror_view(pair_force_);
    std::size_t e = 0;
    for (int i = 0; i < n; ++i) {
      hc(i) = all_counts_[i];
      for (int k = 0; k < all_counts_[i]; ++k, ++e) {
        const std::int64_t g = all_partners_[e];
        const int row = g >= 0 && std::size_t(g) < row_of_gid_.size() ? row_of_gid_[std::size_t(g)] : -1;
        if (row < 0) throw std::logic_error("gathered sample: partner id " + std::to_string(g) + " is on no rank");
        hn(i, k) = row;
        for (int c = 0; c < 5; ++c) hf(i, k, c) = all_forces_[5 * e + c];
      }
    }
    Kokkos::deep_copy(count_, hc);
    Kokkos::deep_copy(neigh_, hn);
    Kokkos::deep_copy(pair_force_, hf);
    out.list.count = count_;
    out.list.neigh = neigh_;
    out.stats.pair_force = pair_force_;
  }
};

}  // namespace repose
