#pragma once
// Cell binning and a full Verlet neighbour list with a skin, plus the contact history (tangential
// springs) stored alongside it. Rows are sorted by the partner's global id, which gives the
// canonical summation order that makes forces independent of the thread count, and lets the
// history be carried from one build to the next by a merge on global ids (never local indices).
#include <Kokkos_Core.hpp>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/Box.hpp"
#include "core/Particles.hpp"
#include "core/PermuteRows.hpp"

namespace repose {

// Where a list looks for neighbours: the periodic box (one process), or a process's subdomain
// widened by the interaction range on each side, not periodic (its ghosts are periodic images).
struct BinRegion {
  double lo[2], len[2];
  bool periodic;
};

template <class Space>
struct NeighborList {
  using memory_space = typename Space::memory_space;
  template <class T> using View = Kokkos::View<T, Kokkos::LayoutRight, memory_space>;

  double skin = 0.1;
  bool with_history = true;
  int max_neighbors = 24;
  int builds = 0;       // builds so far, this run and the runs it continues (the spatial sort's schedule)
  bool built = false;   // rows exist here: the springs to carry, the rows to migrate (never restored)

  View<int**> neigh;                // neigh(i, k): local index of i's k-th neighbour
  View<int*> count;                 // number of neighbours of i (0 for frozen particles)
  // How many of i's neighbours have a lower global id than i: rows are sorted, so these come
  // first, and the contact kernel knows which side of a pair it is on without loading gid(j).
  View<int*> lower;
  View<std::int64_t**> partner;     // global id of neigh(i, k): the key of the history
  View<double** [3]> shear;         // tangential spring of the pair (i, neigh(i, k))

  // Cell grid of the last build (kept for the tests and the log).
  int ncell[3] = {1, 1, 1};
  double cutoff = 0;

  // One process: the periodic box, every particle at its position.
  void build(const Particles<Space>& p, const Box& box) {
    build(p, BinRegion{{box.lo[0], box.lo[1]}, {box.length(0), box.length(1)}, true}, p.x, box, max_radius(p));
  }

  // Rows for the owned particles [0, p.n); partners among the owned particles and the ghosts,
  // binned at the positions xb in `region`; rmax: the largest radius anywhere (all processes).
  void build(const Particles<Space>& p, const BinRegion& region, const View<double* [3]>& xb, const Box& box, double rmax) {
    Kokkos::Profiling::pushRegion("repose::NeighborList::build");
    cutoff = 2.0 * rmax + skin;
    for (int d = 0; d < 2; ++d) {
      if (region.periodic && box.length(d) < 2.0 * cutoff)
        throw std::runtime_error("box length " + std::to_string(box.length(d)) + " in " +
                                 std::string(1, "xy"[d]) + " is below twice the interaction range " + std::to_string(cutoff) +
                                 "; enlarge the box or reduce the skin");
    }
    double zlo = 0;
    bin(p, region, xb, zlo);
    // The previous rows become the spare set, whose springs carry_history() reads.
    const bool have_old = built && with_history;
    std::swap(count, old_count_);
    std::swap(partner, old_partner_);
    std::swap(shear, old_shear_);
    ensure(count, "count", p.n);
    int needed = 0;
    do {
      if (needed > max_neighbors) max_neighbors = needed + needed / 4 + 4;
      ensure(neigh, "neigh", p.n, max_neighbors);
      needed = fill(p, region, xb, box, zlo);
    } while (needed > max_neighbors);
    sort_rows(p);
    if (with_history) carry_history(p, have_old);
    Kokkos::deep_copy(p.x_build, p.x);
    built = true;
    ++builds;
    Kokkos::Profiling::popRegion();
  }

  // Buffers are reused from build to build and only reallocated, uninitialised, when they must grow:
  // every entry that is read is written first.
  // `zeroed`: a new buffer starts at zero (history rows, whose unused tail travels with a
  // migrating particle and must hold numbers).
  template <class V>
  static void ensure(V& v, const char* label, std::size_t n0, std::size_t n1 = 0, bool zeroed = false) {
    if (v.extent(0) == n0 && (n1 == 0 || v.extent(1) == n1)) return;
    if (zeroed) v = n1 == 0 ? V(std::string(label), n0) : V(std::string(label), n0, n1);
    else if (n1 == 0) v = V(Kokkos::view_alloc(std::string(label), Kokkos::WithoutInitializing), n0);
    else v = V(Kokkos::view_alloc(std::string(label), Kokkos::WithoutInitializing), n0, n1);
  }

  static double max_radius(const Particles<Space>& p) {
    double r = 0;
    auto radius = p.radius;
    Kokkos::parallel_reduce("repose::max_radius", Kokkos::RangePolicy<Space>(0, p.n),
        KOKKOS_LAMBDA(int i, double& m) { if (radius(i) > m) m = radius(i); }, Kokkos::Max<double>(r));
    return r;
  }

  // Counting sort of the owned particles and the ghosts into cells of the region (z from the
  // lowest particle up).
  void bin(const Particles<Space>& p, const BinRegion& region, const View<double* [3]>& xb, double& zlo) {
    const auto x = xb;
    const int nbin = p.n + p.n_ghost;
    double zmin = 0, zmax = 0;
    Kokkos::parallel_reduce("repose::zmin", Kokkos::RangePolicy<Space>(0, nbin),
        KOKKOS_LAMBDA(int i, double& m) { if (x(i, 2) < m) m = x(i, 2); }, Kokkos::Min<double>(zmin));
    Kokkos::parallel_reduce("repose::zmax", Kokkos::RangePolicy<Space>(0, nbin),
        KOKKOS_LAMBDA(int i, double& m) { if (x(i, 2) > m) m = x(i, 2); }, Kokkos::Max<double>(zmax));
    if (!std::isfinite(zmin) || !std::isfinite(zmax))
      throw std::runtime_error("non-finite particle position while binning (see the NaN check)");
    zlo = zmin;
    for (int d = 0; d < 2; ++d) ncell[d] = std::max(1, int(region.len[d] / cutoff));
    ncell[2] = std::max(1, int((zmax - zmin) / cutoff) + 1);
    const int nx = ncell[0], ny = ncell[1], nz = ncell[2], ncells = nx * ny * nz;
    const double sx = region.len[0] / nx, sy = region.len[1] / ny, sz = cutoff;
    const double lox = region.lo[0], loy = region.lo[1];
    ensure(cell_of_, "cell_of", nbin);
    if (cell_count_.extent(0) < std::size_t(ncells + 1)) cell_count_ = View<int*>("cell_count", ncells + 1);
    Kokkos::deep_copy(cell_count_, 0);
    ensure(cell_start_, "cell_start", ncells + 1);
    ensure(cell_members_, "cell_members", nbin);
    const auto cell_of = cell_of_;
    const auto fill_count = cell_count_;
    const auto start = cell_start_;
    const auto members = cell_members_;
    Kokkos::parallel_for("repose::bin_count", Kokkos::RangePolicy<Space>(0, nbin), KOKKOS_LAMBDA(int i) {
      const int cx = kmin(nx - 1, kmax(0, int((x(i, 0) - lox) / sx)));
      const int cy = kmin(ny - 1, kmax(0, int((x(i, 1) - loy) / sy)));
      const int cz = kmin(nz - 1, kmax(0, int((x(i, 2) - zmin) / sz)));
      const int c = (cz * ny + cy) * nx + cx;
      cell_of(i) = c;
      Kokkos::atomic_increment(&fill_count(c));
    });
    Kokkos::parallel_scan("repose::bin_offsets", Kokkos::RangePolicy<Space>(0, ncells + 1),
        KOKKOS_LAMBDA(int c, int& sum, bool final) {
          if (final) start(c) = sum;
          sum += fill_count(c);
        });
    Kokkos::deep_copy(fill_count, 0);
    Kokkos::parallel_for("repose::bin_fill", Kokkos::RangePolicy<Space>(0, nbin), KOKKOS_LAMBDA(int i) {
      const int c = cell_of(i);
      members(start(c) + Kokkos::atomic_fetch_add(&fill_count(c), 1)) = i;  // order fixed later by sort_rows
    });
  }

  // The cells next to cell c along an axis of n cells: wrapped in a periodic region (each cell
  // once when there are fewer than 3), clipped otherwise. Returns how many.
  KOKKOS_INLINE_FUNCTION static int adjacent_cells(int c, int n, bool periodic, int* out) {
    int m = 0;
    if (periodic) {
      for (int a = 0; a < kmin(n, 3); ++a) out[m++] = n < 3 ? a : (c + a - 1 + n) % n;
    } else {
      for (int a = kmax(0, c - 1); a <= kmin(n - 1, c + 1); ++a) out[m++] = a;
    }
    return m;
  }

  // Finds the neighbours of every owned flowing particle; returns the longest row (which may
  // exceed max_neighbors, in which case the caller grows the list and calls again).
  int fill(const Particles<Space>& p, const BinRegion& region, const View<double* [3]>& xb, const Box& box, double zlo) {
    const auto start = cell_start_;
    const auto members = cell_members_;
    const auto x = xb;
    auto radius = p.radius; auto flag = p.flag;
    auto nl = neigh; auto cnt = count;
    const int nx = ncell[0], ny = ncell[1], nz = ncell[2], maxn = max_neighbors;
    const double sx = region.len[0] / nx, sy = region.len[1] / ny, sz = cutoff, sk = skin;
    const double lox = region.lo[0], loy = region.lo[1];
    const bool periodic = region.periodic;
    const Box b_ = box;
    int longest = 0;
    Kokkos::parallel_reduce("repose::neighbor_fill", Kokkos::RangePolicy<Space>(0, p.n),
        KOKKOS_LAMBDA(int i, int& lmax) {
          int c = 0;
          if (flag(i) != Frozen) {
            const Vec3 xi = load3(x, i);
            const int cx = kmin(nx - 1, kmax(0, int((xi.x - lox) / sx)));
            const int cy = kmin(ny - 1, kmax(0, int((xi.y - loy) / sy)));
            const int cz = kmin(nz - 1, kmax(0, int((xi.z - zlo) / sz)));
            int xs[3], ys[3];
            const int mx = adjacent_cells(cx, nx, periodic, xs), my = adjacent_cells(cy, ny, periodic, ys);
            const double ri = radius(i) + sk;
            for (int kz = kmax(0, cz - 1); kz <= kmin(nz - 1, cz + 1); ++kz)
              for (int b = 0; b < my; ++b) {
                const int row = (kz * ny + ys[b]) * nx;
                for (int a = 0; a < mx; ++a) {
                  const int cell = row + xs[a];
                  for (int m = start(cell); m < start(cell + 1); ++m) {
                    const int j = members(m);
                    Vec3 d = xi - load3(x, j);
                    if (periodic) b_.minimum_image(d);
                    const double rc = ri + radius(j);
                    if (norm2(d) < rc * rc && j != i) {
                      if (c < maxn) nl(i, c) = j;
                      ++c;
                    }
                  }
                }
              }
          }
          cnt(i) = c;
          if (c > lmax) lmax = c;
        },
        Kokkos::Max<int>(longest));
    return longest;
  }

  // Insertion sort of each row by partner global id: the canonical order of the force sum.
  void sort_rows(const Particles<Space>& p) {
    ensure(lower, "lower", p.n);
    auto nl = neigh; auto cnt = count; auto gid = p.gid; auto low = lower;
    Kokkos::parallel_for("repose::neighbor_sort", Kokkos::RangePolicy<Space>(0, p.n), KOKKOS_LAMBDA(int i) {
      for (int a = 1; a < cnt(i); ++a) {
        const int j = nl(i, a);
        const std::int64_t key = gid(j);
        int b = a - 1;
        for (; b >= 0 && gid(nl(i, b)) > key; --b) nl(i, b + 1) = nl(i, b);
        nl(i, b + 1) = j;
      }
      int below = 0;
      while (below < cnt(i) && gid(nl(i, below)) < gid(i)) ++below;
      low(i) = below;
    });
  }

  // New history rows: each pair keeps its spring if it was in the previous list (merge of two
  // gid-sorted rows), otherwise starts at zero.
  void carry_history(const Particles<Space>& p, bool have_old) {
    ensure(partner, "partner", p.n, max_neighbors, true);
    ensure(shear, "shear", p.n, max_neighbors, true);
    const auto old_count = old_count_;
    const auto old_partner = old_partner_;
    const auto old_shear = old_shear_;
    auto nl = neigh; auto cnt = count; auto gid = p.gid; auto part = partner; auto sh = shear;
    Kokkos::parallel_for("repose::history_carry", Kokkos::RangePolicy<Space>(0, p.n), KOKKOS_LAMBDA(int i) {
      int o = 0;
      const int nold = have_old ? old_count(i) : 0;
      for (int k = 0; k < cnt(i); ++k) {
        const std::int64_t key = gid(nl(i, k));
        part(i, k) = key;
        while (o < nold && old_partner(i, o) < key) ++o;
        const bool found = o < nold && old_partner(i, o) == key;
        for (int d = 0; d < 3; ++d) sh(i, k, d) = found ? old_shear(i, o, d) : 0.0;
      }
    });
  }

  // The current rows (count, partners, springs) follow their particles when these are reordered
  // or migrate; the next build carries their springs over by global id (neigh is rebuilt then).
  template <class Visit>
  void for_each_history_field(Visit&& visit) {
    visit(count);
    if (with_history) { visit(partner); visit(shear); }
  }

  // Memory held by the list, its history and the spare set.
  std::size_t bytes() const {
    return neigh.span() * sizeof(int) + (partner.span() + old_partner_.span()) * sizeof(std::int64_t) +
           (shear.span() + old_shear_.span()) * sizeof(double) + (count.span() + old_count_.span() + lower.span()) * sizeof(int) +
           (cell_of_.span() + cell_count_.span() + cell_start_.span() + cell_members_.span()) * sizeof(int);
  }

 private:
  View<int*> old_count_;
  View<std::int64_t**> old_partner_;
  View<double** [3]> old_shear_;
  View<int*> cell_of_, cell_count_, cell_start_, cell_members_;
};

}  // namespace repose
