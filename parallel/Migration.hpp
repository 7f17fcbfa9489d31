#pragma once
// Migration: owned particles that left this rank's subdomain (found after the periodic wrap, at a
// neighbour rebuild) move to the rank that now owns them, along x and then along y, with every
// per-particle field, their share of the energy ledger and their contact-history rows, so no
// tangential spring is ever lost or duplicated. The same compaction keeps, at the start of a run,
// the particles a rank owns out of the whole scene.
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/ContactLoop.hpp"
#include "core/NeighborList.hpp"
#include "core/Particles.hpp"
#include "core/PermuteRows.hpp"
#include "parallel/Decomposition.hpp"
#include "parallel/MessageExchange.hpp"
#include "parallel/RowBuffer.hpp"

namespace repose {

// Every per-particle View that belongs to an owned particle, in one fixed order.
template <class Space, class Visit>
void visit_owned_fields(Particles<Space>& p, ContactStats<Space>& st, NeighborList<Space>* list, Visit& visit) {
  p.for_each_field(visit);
  st.for_each_field(visit);
  if (list) list->for_each_history_field(visit);
}

// Replaces every View it is shown by the rows keep(0..nkeep) followed by the rows of `in[0]` and
// `in[1]` (particles arriving from the two sides).
template <class Space>
struct RowCompactor {
  RowIndex<Space> keep;
  int nkeep = 0;
  RowBuffer<Space> in[2];
  int offset = 0;
  template <class V>
  void operator()(V& v) {
    const int n0 = int(in[0].extent(0)), n1 = int(in[1].extent(0));
    auto layout = v.layout();
    layout.dimension[0] = nkeep + n0 + n1;
    V out(Kokkos::view_alloc(v.label(), Kokkos::WithoutInitializing), layout);
    Kokkos::parallel_for("repose::compact_rows", Kokkos::RangePolicy<Space>(0, nkeep),
                         GatherRows<V, RowIndex<Space>>{out, v, keep});
    RowUnpacker<Space> from_lower{in[0], nkeep, n0, offset};
    from_lower(out);
    RowUnpacker<Space> from_upper{in[1], nkeep + n0, n1, offset};
    from_upper(out);
    offset += row_width(v);
    v = out;
  }
};

// The rows i < n whose position `pos` lies inside the subdomain along both axes (side -1), or,
// along `axis`, in this rank's slab (side 2), in the slab of the lower neighbour (side 0) or in that
// of the upper neighbour (side 1). Neighbours are periodic: a particle that left the box at
// x < 0 was wrapped to the far end, which is the lower neighbour's slab. With two slabs both
// neighbours are one rank, and side 0 takes everything.
template <class Space, class Pos>
RowIndex<Space> rows_by_side(const Pos& pos, int n, const Decomposition& dd, int axis, int side, int& count) {
  const double lo0 = dd.lo[0], hi0 = dd.hi[0], lo1 = dd.lo[1], hi1 = dd.hi[1];
  const int k = dd.dims[axis], c = dd.coord[axis];
  const auto& b = dd.bounds[axis];
  const double below_lo = b[(c - 1 + k) % k], below_hi = b[(c - 1 + k) % k + 1];
  const double above_lo = b[(c + 1) % k], above_hi = b[(c + 1) % k + 1];
  const double lo = dd.lo[axis], hi = dd.hi[axis];
  return select_rows<Space>(n, KOKKOS_LAMBDA(int i) {
    if (side < 0) return pos(i, 0) >= lo0 && pos(i, 0) < hi0 && pos(i, 1) >= lo1 && pos(i, 1) < hi1;
    const double x = pos(i, axis);
    const bool below = x >= below_lo && x < below_hi;
    if (side == 0) return below;
    if (side == 1) return !below && x >= above_lo && x < above_hi;
    return x >= lo && x < hi;
  }, count);
}

// Keeps the owned particles of a whole scene present on every rank (positions `pos`: x at a fresh
// start, x_build when continuing from a checkpoint, which is where ownership was last decided).
template <class Space, class Pos>
void keep_owned(Particles<Space>& p, ContactStats<Space>& st, const Pos& pos, const Decomposition& dd) {
  RowCompactor<Space> compact;
  compact.keep = rows_by_side<Space>(pos, p.n, dd, 0, -1, compact.nkeep);
  visit_owned_fields<Space>(p, st, nullptr, compact);
  p.n = compact.nkeep;
  p.n_ghost = 0;
}

// Gives every rank the same history row width (the widest), so rows travel in one format.
template <class Space>
void agree_history_width(NeighborList<Space>& list, MPI_Comm comm) {
  if (!list.with_history) return;
  int width = int(list.partner.extent(1));
  MPI_Allreduce(MPI_IN_PLACE, &width, 1, MPI_INT, MPI_MAX, comm);
  if (width == int(list.partner.extent(1))) return;
  Kokkos::resize(list.partner, list.partner.extent(0), width);
  Kokkos::resize(list.shear, list.shear.extent(0), width);
}

template <class Space>
void migrate(Particles<Space>& p, ContactStats<Space>& st, NeighborList<Space>& list, const Decomposition& dd) {
  Kokkos::Profiling::pushRegion("repose::migrate");
  agree_history_width(list, dd.comm);
  for (int d = 0; d < 2; ++d) {
    if (dd.dims[d] == 1) continue;  // the periodic wrap has already put every particle back
    RowCompactor<Space> compact;
    compact.keep = rows_by_side<Space>(p.x, p.n, dd, d, 2, compact.nkeep);
    int leaving[2] = {0, 0};
    for (int s = 0; s < 2; ++s) {
      RowWidth w;
      visit_owned_fields<Space>(p, st, &list, w);
      RowPacker<Space> pack;
      pack.idx = rows_by_side<Space>(p.x, p.n, dd, d, s, pack.rows);
      leaving[s] = pack.rows;
      pack.buf = RowBuffer<Space>(Kokkos::view_alloc("migrate", Kokkos::WithoutInitializing), pack.rows, w.width);
      visit_owned_fields<Space>(p, st, &list, pack);
      // Side s goes to neighbour s; what arrives comes from the other side.
      compact.in[1 - s] = exchange_rows<Space>(dd.comm, pack.buf, pack.rows, dd.neighbor[d][s], dd.neighbor[d][1 - s], 200 + 4 * d + 2 * s);
    }
    if (compact.nkeep + leaving[0] + leaving[1] != p.n)
      throw std::runtime_error("migration: " + std::to_string(p.n - compact.nkeep - leaving[0] - leaving[1]) +
                               " particles of rank " + std::to_string(dd.rank) + " moved beyond the neighbouring "
                               "subdomain between two neighbour builds (they move at most half the skin)");
    visit_owned_fields<Space>(p, st, &list, compact);
    p.n = compact.nkeep + int(compact.in[0].extent(0) + compact.in[1].extent(0));
    p.n_ghost = 0;
  }
  Kokkos::Profiling::popRegion();
}

}  // namespace repose
