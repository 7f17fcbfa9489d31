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

namespace repose {

template <class Space>
struct NeighborList {
  using memory_space = typename Space::memory_space;
  template <class T> using View = Kokkos::View<T, Kokkos::LayoutRight, memory_space>;

  double skin = 0.1;
  bool with_history = true;
  int max_neighbors = 24;
  int builds = 0;

  View<int**> neigh;                // neigh(i, k): local index of i's k-th neighbour
  View<int*> count;                 // number of neighbours of i (0 for frozen particles)
  View<std::int64_t**> partner;     // global id of neigh(i, k): the key of the history
  View<double** [3]> shear;         // tangential spring of the pair (i, neigh(i, k))

  // Cell grid of the last build (kept for the tests and the log).
  int ncell[3] = {1, 1, 1};
  double cutoff = 0;

  void build(const Particles<Space>& p, const Box& box) {
    Kokkos::Profiling::pushRegion("repose::NeighborList::build");
    const double rmax = max_radius(p);
    cutoff = 2.0 * rmax + skin;
    for (int d = 0; d < 2; ++d) {
      if (box.length(d) < 2.0 * cutoff)
        throw std::runtime_error("box length " + std::to_string(box.length(d)) + " in " +
                                 std::string(1, "xy"[d]) + " is below twice the interaction range " + std::to_string(cutoff) +
                                 "; enlarge the box or reduce the skin");
    }
    View<int*> cell_start, cell_members;
    double zlo = 0;
    bin(p, box, zlo, cell_start, cell_members);
    View<std::int64_t**> old_partner = partner;
    View<double** [3]> old_shear = shear;
    View<int*> old_count = count;
    count = View<int*>("count", p.n);
    int needed = 0;
    do {
      if (needed > max_neighbors) max_neighbors = needed + needed / 4 + 4;
      neigh = View<int**>("neigh", p.n, max_neighbors);
      needed = fill(p, box, zlo, cell_start, cell_members);
    } while (needed > max_neighbors);
    sort_rows(p);
    if (with_history) carry_history(p, old_count, old_partner, old_shear);
    Kokkos::deep_copy(p.x_build, p.x);
    ++builds;
    Kokkos::Profiling::popRegion();
  }

  static double max_radius(const Particles<Space>& p) {
    double r = 0;
    auto radius = p.radius;
    Kokkos::parallel_reduce("repose::max_radius", Kokkos::RangePolicy<Space>(0, p.n),
        KOKKOS_LAMBDA(int i, double& m) { if (radius(i) > m) m = radius(i); }, Kokkos::Max<double>(r));
    return r;
  }

  // Counting sort of particles into cells (x, y periodic; z from the lowest particle up).
  void bin(const Particles<Space>& p, const Box& box, double& zlo, View<int*>& start, View<int*>& members) {
    auto x = p.x;
    double zmin = 0, zmax = 0;
    Kokkos::parallel_reduce("repose::zmin", Kokkos::RangePolicy<Space>(0, p.n),
        KOKKOS_LAMBDA(int i, double& m) { if (x(i, 2) < m) m = x(i, 2); }, Kokkos::Min<double>(zmin));
    Kokkos::parallel_reduce("repose::zmax", Kokkos::RangePolicy<Space>(0, p.n),
        KOKKOS_LAMBDA(int i, double& m) { if (x(i, 2) > m) m = x(i, 2); }, Kokkos::Max<double>(zmax));
    if (!std::isfinite(zmin) || !std::isfinite(zmax))
      throw std::runtime_error("non-finite particle position while binning (see the NaN check)");
    zlo = zmin;
    for (int d = 0; d < 2; ++d) ncell[d] = std::max(1, int(box.length(d) / cutoff));
    ncell[2] = std::max(1, int((zmax - zmin) / cutoff) + 1);
    const int nx = ncell[0], ny = ncell[1], nz = ncell[2], ncells = nx * ny * nz;
    const double sx = box.length(0) / nx, sy = box.length(1) / ny, sz = cutoff;
    const double lox = box.lo[0], loy = box.lo[1];
    View<int*> cell_of("cell_of", p.n), fill_count("cell_count", ncells + 1);
    Kokkos::parallel_for("repose::bin_count", Kokkos::RangePolicy<Space>(0, p.n), KOKKOS_LAMBDA(int i) {
      const int cx = kmin(nx - 1, kmax(0, int((x(i, 0) - lox) / sx)));
      const int cy = kmin(ny - 1, kmax(0, int((x(i, 1) - loy) / sy)));
      const int cz = kmin(nz - 1, kmax(0, int((x(i, 2) - zmin) / sz)));
      const int c = (cz * ny + cy) * nx + cx;
      cell_of(i) = c;
      Kokkos::atomic_increment(&fill_count(c));
    });
    start = View<int*>("cell_start", ncells + 1);
    Kokkos::parallel_scan("repose::bin_offsets", Kokkos::RangePolicy<Space>(0, ncells + 1),
        KOKKOS_LAMBDA(int c, int& sum, bool final) {
          if (final) start(c) = sum;
          sum += fill_count(c);
        });
    Kokkos::deep_copy(fill_count, 0);
    members = View<int*>("cell_members", p.n);
    Kokkos::parallel_for("repose::bin_fill", Kokkos::RangePolicy<Space>(0, p.n), KOKKOS_LAMBDA(int i) {
      const int c = cell_of(i);
      members(start(c) + Kokkos::atomic_fetch_add(&fill_count(c), 1)) = i;  // order fixed later by sort_rows
    });
  }

  // Finds the neighbours of every flowing particle; returns the longest row (which may exceed
  // max_neighbors, in which case the caller grows the list and calls again).
  int fill(const Particles<Space>& p, const Box& box, double zlo, View<int*> start, View<int*> members) {
    auto x = p.x; auto radius = p.radius; auto flag = p.flag;
    auto nl = neigh; auto cnt = count;
    const int nx = ncell[0], ny = ncell[1], nz = ncell[2], maxn = max_neighbors;
    const double sx = box.length(0) / nx, sy = box.length(1) / ny, sz = cutoff, sk = skin;
    const double lox = box.lo[0], loy = box.lo[1];
    const Box b = box;
    int longest = 0;
    Kokkos::parallel_reduce("repose::neighbor_fill", Kokkos::RangePolicy<Space>(0, p.n),
        KOKKOS_LAMBDA(int i, int& lmax) {
          int c = 0;
          if (flag(i) != Frozen) {
            const Vec3 xi = load3(x, i);
            const int cx = kmin(nx - 1, kmax(0, int((xi.x - lox) / sx)));
            const int cy = kmin(ny - 1, kmax(0, int((xi.y - loy) / sy)));
            const int cz = kmin(nz - 1, kmax(0, int((xi.z - zlo) / sz)));
            // With fewer than 3 cells in a periodic direction, visit each cell once.
            const int x0 = nx < 3 ? 0 : cx - 1, x1 = nx < 3 ? nx - 1 : cx + 1;
            const int y0 = ny < 3 ? 0 : cy - 1, y1 = ny < 3 ? ny - 1 : cy + 1;
            for (int kz = kmax(0, cz - 1); kz <= kmin(nz - 1, cz + 1); ++kz)
              for (int ky = y0; ky <= y1; ++ky)
                for (int kx = x0; kx <= x1; ++kx) {
                  const int cell = (kz * ny + (ky + ny) % ny) * nx + (kx + nx) % nx;
                  for (int m = start(cell); m < start(cell + 1); ++m) {
                    const int j = members(m);
                    if (j == i) continue;
                    Vec3 d = xi - load3(x, j);
                    b.minimum_image(d);
                    const double rc = radius(i) + radius(j) + sk;
                    if (norm2(d) < rc * rc) {
                      if (c < maxn) nl(i, c) = j;
                      ++c;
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
    auto nl = neigh; auto cnt = count; auto gid = p.gid;
    Kokkos::parallel_for("repose::neighbor_sort", Kokkos::RangePolicy<Space>(0, p.n), KOKKOS_LAMBDA(int i) {
      for (int a = 1; a < cnt(i); ++a) {
        const int j = nl(i, a);
        const std::int64_t key = gid(j);
        int b = a - 1;
        for (; b >= 0 && gid(nl(i, b)) > key; --b) nl(i, b + 1) = nl(i, b);
        nl(i, b + 1) = j;
      }
    });
  }

  // New history rows: each pair keeps its spring if it was in the previous list (merge of two
  // gid-sorted rows), otherwise starts at zero.
  void carry_history(const Particles<Space>& p, View<int*> old_count, View<std::int64_t**> old_partner,
                     View<double** [3]> old_shear) {
    partner = View<std::int64_t**>("partner", p.n, max_neighbors);
    shear = View<double** [3]>("shear", p.n, max_neighbors);
    const bool have_old = old_count.extent(0) == std::size_t(p.n);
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

  // Memory held by the list and its history.
  std::size_t bytes() const {
    return neigh.span() * sizeof(int) + partner.span() * sizeof(std::int64_t) +
           shear.span() * sizeof(double) + count.span() * sizeof(int);
  }
};

}  // namespace repose
