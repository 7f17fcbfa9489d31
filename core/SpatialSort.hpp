#pragma once
// Reorders the particles in memory by cell (then by global id), so that neighbours sit close in
// memory. Every per-particle array moves, and so do the contact-history rows, which are keyed by
// the partners' global ids: the trajectory does not change at all (tested bit for bit).
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <numeric>
#include <vector>

#include "core/Box.hpp"
#include "core/ContactLoop.hpp"
#include "core/NeighborList.hpp"
#include "core/Particles.hpp"
#include "core/PermuteRows.hpp"

namespace repose {

// The order: cells of size `cell` in x, y, z (x fastest), then global id; decided on the host
// (a sort of N keys every few hundred steps), applied on the device.
template <class Space>
Kokkos::View<int*, typename Space::memory_space> spatial_order(const Particles<Space>& p, const Box& box, double cell) {
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.x);
  auto gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.gid);
  double zmin = 1e300;
  for (int i = 0; i < p.n; ++i) zmin = std::min(zmin, x(i, 2));
  const long nx = std::max(1L, long(box.length(0) / cell)), ny = std::max(1L, long(box.length(1) / cell));
  std::vector<std::pair<long, std::int64_t>> key(p.n);
  for (int i = 0; i < p.n; ++i) {
    const long cx = std::min(nx - 1, std::max(0L, long((x(i, 0) - box.lo[0]) / cell)));
    const long cy = std::min(ny - 1, std::max(0L, long((x(i, 1) - box.lo[1]) / cell)));
    const long cz = std::max(0L, long((x(i, 2) - zmin) / cell));
    key[i] = {(cz * ny + cy) * nx + cx, gid(i)};
  }
  std::vector<int> order(p.n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  Kokkos::View<int*, typename Space::memory_space> perm("perm", p.n);
  auto h = Kokkos::create_mirror_view(perm);
  for (int i = 0; i < p.n; ++i) h(i) = order[i];
  Kokkos::deep_copy(perm, h);
  return perm;
}

template <class Space>
void sort_spatially(Particles<Space>& p, ContactStats<Space>& st, NeighborList<Space>& list, const Box& box) {
  Kokkos::Profiling::pushRegion("repose::sort_spatially");
  const auto perm = spatial_order(p, box, list.cutoff > 0 ? list.cutoff : 1.0);
  const auto permute = [&](auto& view) { permute_rows<Space>(view, perm); };
  p.for_each_field(permute);
  st.for_each_field(permute);
  list.for_each_history_field(permute);
  Kokkos::Profiling::popRegion();
}

}  // namespace repose
