#pragma once
// Ghost particles: copies of the particles within the interaction range of this rank's subdomain,
// from the neighbouring ranks and from the periodic images (with one rank along an axis, a rank is
// its own neighbour). Exchanged along x, then along y including the x ghosts, so corners arrive in
// two hops. Ghosts keep their owners' positions; only their binning positions `xb` carry the
// periodic shift, so every pair's separation is computed from the same numbers on any rank count
// (minimum image), and forces are bitwise those of a single process.
#include <Kokkos_Core.hpp>
#include <vector>

#include "core/Particles.hpp"
#include "parallel/Decomposition.hpp"
#include "parallel/MessageExchange.hpp"
#include "parallel/RowBuffer.hpp"

namespace repose {

// The rows i < n with xb(i, axis) below `face` (lower) or at or above it (upper).
template <class Space, class Pos>
RowIndex<Space> rows_near_face(const Pos& xb, int n, int axis, bool lower, double face, int& count) {
  return select_rows<Space>(n, KOKKOS_LAMBDA(int i) { return lower ? xb(i, axis) < face : xb(i, axis) >= face; }, count);
}

template <class Space>
void add_to_column(const RowBuffer<Space>& buf, int rows, int column, double shift) {
  Kokkos::parallel_for("repose::halo_shift", Kokkos::RangePolicy<Space>(0, rows),
                       KOKKOS_LAMBDA(int k) { buf(k, column) += shift; });
}

template <class Space>
class HaloExchange {
 public:
  using Positions = Kokkos::View<double* [3], Kokkos::LayoutRight, typename Space::memory_space>;

  // Rebuilds the ghosts after a migration; `range` is the neighbour list's cutoff (skin included).
  void build(Particles<Space>& p, const Decomposition& dd, double range) {
    Kokkos::Profiling::pushRegion("repose::HaloExchange::build");
    links_.clear();
    p.n_ghost = 0;
    grow(p, p.n);
    Kokkos::deep_copy(first_rows(xb, p.n), first_rows(p.x, p.n));
    for (int d = 0; d < 2; ++d) {
      const int scanned = p.n + p.n_ghost;  // owned and the ghosts of the earlier axes
      Link side[2];
      for (int s = 0; s < 2; ++s) side[s] = select(d, s, scanned, dd, range);
      for (int s = 0; s < 2; ++s) receive_ghosts(p, dd, side[s]);
    }
    Kokkos::Profiling::popRegion();
  }

  // Every step: the ghosts' positions, velocities and spins from their owners, in build order.
  void update(const Particles<Space>& p, MPI_Comm comm) {
    Kokkos::Profiling::pushRegion("repose::HaloExchange::update");
    for (std::size_t l = 0; l < links_.size(); ++l) {
      const Link& k = links_[l];
      RowPacker<Space> pack{k.send_buf, k.send, k.nsend};
      pack(p.x); pack(p.v); pack(p.omega);
      exchange_rows_into<Space>(comm, k.send_buf, k.nsend, k.recv_buf, k.nrecv, k.to, k.from, 100 + int(l));
      RowUnpacker<Space> unpack{k.recv_buf, k.recv_start, k.nrecv};
      unpack(p.x); unpack(p.v); unpack(p.omega);
    }
    Kokkos::Profiling::popRegion();
  }

  Positions xb;  // binning positions: owned x, ghosts x shifted by their periodic image

 private:
  struct Link {
    RowIndex<Space> send;
    int nsend = 0, to = 0, from = 0, axis = 0;
    double shift = 0;
    int recv_start = 0, nrecv = 0;
    RowBuffer<Space> send_buf, recv_buf;  // the every-step update's: positions, velocities, spins
  };

  // Side 0 sends the particles within `range` of the lower face to the lower neighbour, side 1
  // those near the upper face upward; across the box edge their binning position moves by L.
  Link select(int d, int s, int scanned, const Decomposition& dd, double range) {
    Link k;
    k.axis = d;
    k.to = dd.neighbor[d][s];
    k.from = dd.neighbor[d][1 - s];
    const bool edge = s == 0 ? dd.coord[d] == 0 : dd.coord[d] == dd.dims[d] - 1;
    k.shift = edge ? (s == 0 ? dd.length[d] : -dd.length[d]) : 0.0;
    const double face = s == 0 ? dd.lo[d] + range : dd.hi[d] - range;
    k.send = rows_near_face<Space>(xb, scanned, d, s == 0, face, k.nsend);
    return k;
  }

  void receive_ghosts(Particles<Space>& p, const Decomposition& dd, Link k) {
    RowWidth w;
    ghost_fields(p, w);
    RowPacker<Space> pack{RowBuffer<Space>(Kokkos::view_alloc("ghosts", Kokkos::WithoutInitializing), k.nsend, w.width), k.send, k.nsend};
    ghost_fields(p, pack);
    if (k.shift != 0.0) add_to_column<Space>(pack.buf, k.nsend, w.width - 3 + k.axis, k.shift);
    const auto recv = exchange_rows<Space>(dd.comm, pack.buf, k.nsend, k.to, k.from, 10 + 2 * int(links_.size()));
    k.recv_start = p.n + p.n_ghost;
    k.nrecv = int(recv.extent(0));
    grow(p, k.recv_start + k.nrecv);
    RowUnpacker<Space> unpack{recv, k.recv_start, k.nrecv};
    ghost_fields(p, unpack);
    p.n_ghost += k.nrecv;
    k.send_buf = RowBuffer<Space>(Kokkos::view_alloc("halo_send", Kokkos::WithoutInitializing), k.nsend, 9);
    k.recv_buf = RowBuffer<Space>(Kokkos::view_alloc("halo_recv", Kokkos::WithoutInitializing), k.nrecv, 9);
    links_.push_back(k);
  }

  // What a ghost carries: what the contact kernel reads of a partner, then its binning position.
  template <class Visit>
  void ghost_fields(Particles<Space>& p, Visit& visit) {
    visit(p.x); visit(p.v); visit(p.omega); visit(p.radius); visit(p.mass); visit(p.gid); visit(p.flag);
    visit(xb);
  }

  void grow(Particles<Space>& p, int rows) {
    p.grow(rows);
    if (int(xb.extent(0)) < rows) Kokkos::resize(xb, p.capacity());
  }

  std::vector<Link> links_;
};

}  // namespace repose
