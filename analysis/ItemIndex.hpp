#pragma once
// Per-particle analysis state is indexed by "item": the rank of a flowing particle's global id
// among this rank's share of them (parallel/RankShare.hpp; one process: all of them).
// Engines reorder particles (spatial sorting, and later migration between ranks), so local
// indices never identify a particle from one sample to the next; the global id does.
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <stdexcept>
#include <vector>

#include "core/Particles.hpp"
#include "parallel/RankShare.hpp"

namespace repose {

// Every flowing particle's id of the (whole) scene `p`, ascending.
template <class Space>
std::vector<std::int64_t> flowing_ids(const Particles<Space>& p) {
  auto gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.gid);
  auto flag = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.flag);
  std::vector<std::int64_t> flowing;
  for (int i = 0; i < p.n; ++i) {
    if (gid(i) < 0) throw std::runtime_error("analysis: negative particle id " + std::to_string(gid(i)));
    if (flag(i) != Frozen) flowing.push_back(gid(i));
  }
  std::sort(flowing.begin(), flowing.end());
  return flowing;
}

template <class Space>
struct ItemIndex {
  using memory_space = typename Space::memory_space;
  IdBlock block;                            // this rank's share: block.items items
  Kokkos::View<int*, memory_space> of_gid;  // item of a gid, -1 for frozen particles and other ranks' share

  ItemIndex(const Particles<Space>& p, const RankGroup& ranks) {
    const std::vector<std::int64_t> flowing = flowing_ids(p);
    block = IdBlock::of(flowing, ranks);
    std::int64_t max_gid = 0;
    auto gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.gid);
    for (int i = 0; i < p.n; ++i) max_gid = std::max(max_gid, gid(i));
    if (max_gid > 4 * std::int64_t(p.n) + 1024)
      throw std::runtime_error("analysis: particle ids up to " + std::to_string(max_gid) + " for " + std::to_string(p.n) +
                               " particles are too sparse for the id table; renumber them 1..N");
    of_gid = Kokkos::View<int*, memory_space>("item_of_gid", max_gid + 1);
    auto h = Kokkos::create_mirror_view(of_gid);
    Kokkos::deep_copy(h, -1);
    for (int k = 0; k < block.items; ++k) h(flowing[std::size_t(block.first + k)]) = k;
    Kokkos::deep_copy(of_gid, h);
  }
  int items() const { return block.items; }
};

}  // namespace repose
