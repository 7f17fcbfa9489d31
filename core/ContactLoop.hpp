#pragma once
// The one generic contact kernel: for every flowing particle, the sum of its contact forces and
// torques over its neighbour row (and over the walls, when the scene has any), plus gravity.
// Every pair is evaluated from the side of its lower global id and its force is negated for the
// other side, so f_ij = -f_ji bit for bit; each particle sums its row in partner-gid order, so the
// result does not depend on the thread count. No atomics.
#include <Kokkos_Core.hpp>

#include "core/Box.hpp"
#include "core/NeighborList.hpp"
#include "core/Particles.hpp"
#include "physics/ContactLaw.hpp"
#include "physics/PlaneWall.hpp"

namespace repose {

constexpr int max_walls = 4;

// Per-particle by-products of the force evaluation, reduced for the log and the energy ledger.
template <class Space>
struct ContactStats {
  template <class T> using View = Kokkos::View<T, Kokkos::LayoutRight, typename Space::memory_space>;
  View<double* [2]> elastic;    // elastic energy (normal, tangential springs) of the contacts i owns
  // Cumulative energy drawn from particle i: [0] by normal dashpots, [1] by tangential dashpots,
  // [2] by all tangential forces (dashpot, spring, Coulomb). Sliding losses follow as
  // [2] - [1] - stored tangential spring energy (measure_thermo).
  View<double* [3]> dissipated;
  View<int* [3]> contacts;      // contacts with flowing partners, with frozen partners, sliding ones
  View<double*> max_overlap;    // largest overlap / smaller diameter among i's contacts
  View<double** [3]> wall_shear; // tangential spring of (i, wall w)
  // Filled only by a recording evaluation (ContactKernel::record), aligned with the neighbour
  // rows: force on i from neigh(i, k) (x, y, z), signed normal force magnitude, and 1 where row i
  // owns the contact (i has the lower gid, or its partner is frozen), else 0. Each contact is
  // owned by exactly one row, which is how the analysis stage counts every contact once.
  View<double** [5]> pair_force;

  void resize(int n) {
    elastic = View<double* [2]>("elastic", n);
    dissipated = View<double* [3]>("dissipated", n);
    contacts = View<int* [3]>("contacts", n);
    max_overlap = View<double*>("max_overlap", n);
    wall_shear = View<double** [3]>("wall_shear", n, max_walls);
  }

  // The per-particle by-products that follow a particle when it is reordered or migrates.
  template <class Visit>
  void for_each_field(Visit&& visit) {
    visit(elastic); visit(dissipated); visit(contacts); visit(max_overlap); visit(wall_shear);
  }
};

template <class View>
KOKKOS_INLINE_FUNCTION Vec3 load_spring(const View& v, int i, int k) { return {v(i, k, 0), v(i, k, 1), v(i, k, 2)}; }
template <class View>
KOKKOS_INLINE_FUNCTION void store_spring(const View& v, int i, int k, const Vec3& s) {
  v(i, k, 0) = s.x; v(i, k, 1) = s.y; v(i, k, 2) = s.z;
}

struct WallSet {
  int count = 0;
  PlaneWall wall[max_walls];
};

// Ledger = false (EngineSetup::energy_ledger): the dissipated energy is not booked, and the
// kernel carries none of the sums it needs; forces and trajectory are the same bit for bit.
template <class Space, class Law, bool HasWalls, bool Ledger = true>
struct ContactKernel {
  template <class T> using View = Kokkos::View<T, Kokkos::LayoutRight, typename Space::memory_space>;
  Particles<Space> p;
  NeighborList<Space> list;
  ContactStats<Space> stats;
  ContactParams params;
  WallSet walls;
  Box box;
  Vec3 gravity;
  double dt;
  double drag;
  // false for the evaluation before the first step: springs are not advanced and no energy is
  // booked as dissipated (LAMMPS' setup does the same).
  bool advance = true;
  // true: store every contact's force in stats.pair_force for the analysis stage.
  bool record = false;

  void run() {
    Kokkos::Profiling::pushRegion("repose::ContactKernel");
    Kokkos::parallel_for("repose::contact_forces", Kokkos::RangePolicy<Space>(0, p.n), *this);
    Kokkos::Profiling::popRegion();
  }

  // Sums over i's contacts. fd_n, fd_t, td_t: non-conservative forces and torque on i, whose power
  // is taken with the full-step velocity v(t+dt) = v(t+dt/2) + dt/2 f/m once the sum is complete,
  // which is what velocity Verlet applies; the half-step velocity alone would make the ledger O(dt).
  struct Accumulator {
    Vec3 f, torque, ft, fd_n, fd_t, td_t;
    double energy_n, energy_t, max_overlap;
    int contacts[3];
    // Zeroed member by member: a default-initialised aggregate this size is cleared by GCC with
    // `rep stos`, whose start-up cost was 9% of the kernel (perf, bench_kernels).
    KOKKOS_INLINE_FUNCTION Accumulator() : f(0, 0, 0), torque(0, 0, 0), ft(0, 0, 0), fd_n(0, 0, 0), fd_t(0, 0, 0),
        td_t(0, 0, 0), energy_n(0), energy_t(0), max_overlap(0), contacts{0, 0, 0} {}
    KOKKOS_INLINE_FUNCTION void add_owned(const ContactForce& c) { energy_n += c.energy_n; energy_t += c.energy_t; }
  };

  KOKKOS_INLINE_FUNCTION void operator()(int i) const {
    if (p.flag(i) == Frozen) {
      store3(p.f, i, Vec3()); store3(p.torque, i, Vec3());
      return;
    }
    Accumulator acc;
    const int lower = list.lower(i);
    for (int k = 0; k < list.count(i); ++k) pair(i, k, k >= lower, acc);
    if constexpr (HasWalls)
      for (int w = 0; w < walls.count; ++w) wall(i, w, acc);
    acc.f += p.mass(i) * gravity;
    if (drag > 0) {
      acc.f -= (drag * p.mass(i)) * load3(p.v, i);
      acc.torque -= (drag * 0.4 * p.mass(i) * p.radius(i) * p.radius(i)) * load3(p.omega, i);
    }
    store3(p.f, i, acc.f);
    store3(p.torque, i, acc.torque);
    stats.elastic(i, 0) = acc.energy_n;
    stats.elastic(i, 1) = acc.energy_t;
    if constexpr (Ledger) if (advance) book_dissipation(i, acc);
    for (int d = 0; d < 3; ++d) stats.contacts(i, d) = acc.contacts[d];
    stats.max_overlap(i) = acc.max_overlap;
  }

  KOKKOS_FORCEINLINE_FUNCTION void book_dissipation(int i, const Accumulator& acc) const {
    const double m = p.mass(i), inertia = 0.4 * m * p.radius(i) * p.radius(i);
    const Vec3 v_full = load3(p.v, i) + (0.5 * dt / m) * acc.f;
    const Vec3 w_full = load3(p.omega, i) + (0.5 * dt / inertia) * acc.torque;
    stats.dissipated(i, 0) -= dot(acc.fd_n, v_full) * dt;
    stats.dissipated(i, 1) -= (dot(acc.fd_t, v_full) + dot(acc.td_t, w_full)) * dt;
    stats.dissipated(i, 2) -= (dot(acc.ft, v_full) + dot(acc.torque, w_full)) * dt;
  }

  // i_first: i has the lower global id of the pair, whose force is then evaluated as on i.
  KOKKOS_FORCEINLINE_FUNCTION void pair(int i, int k, bool i_first, Accumulator& acc) const {
    const int j = list.neigh(i, k);
    const int a = i_first ? i : j, b = i_first ? j : i;
    Vec3 del = load3(p.x, a) - load3(p.x, b);
    box.minimum_image(del);
    const double rsq = norm2(del), ra = p.radius(a), rb = p.radius(b), radsum = ra + rb;
    if (record) stats.pair_force(i, k, 4) = 0.0;
    if (rsq >= radsum * radsum) {
      if constexpr (Law::has_history) for (int d = 0; d < 3; ++d) list.shear(i, k, d) = 0.0;
      return;
    }
    ContactGeometry g;
    g.del = del;
    g.r = std::sqrt(rsq);
    g.rinv = 1.0 / g.r;
    g.overlap = radsum - g.r;
    g.reff = ra * rb / radsum;
    const double ma = p.mass(a), mb = p.mass(b);
    g.meff = p.flag(a) == Frozen ? mb : p.flag(b) == Frozen ? ma : ma * mb / (ma + mb);
    g.vr = load3(p.v, a) - load3(p.v, b);
    if constexpr (Law::needs_rotation) g.wr = g.rinv * (ra * load3(p.omega, a) + rb * load3(p.omega, b));
    if constexpr (Law::has_rolling) g.wrel = load3(p.omega, a) - load3(p.omega, b);
    Vec3 s;
    if constexpr (Law::has_history) s = load_spring(list.shear, i, k);
    const ContactForce c = Law::evaluate(params, dt, g, s, advance);
    if constexpr (Law::has_history) store_spring(list.shear, i, k, s);
    const Vec3 tor = g.rinv * cross(del, c.ft);
    const double ri = i_first ? ra : rb;
    if (i_first) acc.f += c.f; else acc.f -= c.f;
    acc.torque -= ri * tor;
    if constexpr (Ledger) {
      if (i_first) { acc.ft += c.ft; acc.fd_n += c.fd_n; acc.fd_t += c.fd_t; }
      else         { acc.ft -= c.ft; acc.fd_n -= c.fd_n; acc.fd_t -= c.fd_t; }
      acc.td_t -= ri * (g.rinv * cross(del, c.fd_t));
    }
    if constexpr (Law::has_rolling) acc.torque += i_first ? c.torque_roll : -c.torque_roll;
    const bool partner_frozen = p.flag(j) == Frozen;
    if (i_first || partner_frozen) acc.add_owned(c);   // each pair's energies counted once
    if (record) record_pair(i, k, i_first ? c.f : -c.f, c.fn, i_first || partner_frozen);
    ++acc.contacts[partner_frozen ? 1 : 0];
    if (c.sliding) ++acc.contacts[2];
    const double ratio = g.overlap / (2.0 * kmin(ra, rb));
    if (ratio > acc.max_overlap) acc.max_overlap = ratio;
  }

  KOKKOS_INLINE_FUNCTION void record_pair(int i, int k, const Vec3& f, double fn, bool owned) const {
    stats.pair_force(i, k, 0) = f.x; stats.pair_force(i, k, 1) = f.y; stats.pair_force(i, k, 2) = f.z;
    stats.pair_force(i, k, 3) = fn;
    stats.pair_force(i, k, 4) = owned ? 1.0 : 0.0;
  }

  KOKKOS_FORCEINLINE_FUNCTION void wall(int i, int w, Accumulator& acc) const {
    const PlaneWall& pw = walls.wall[w];
    const Vec3 xi = load3(p.x, i);
    const double dist = dot(xi - pw.point, pw.normal), ri = p.radius(i);
    if (dist >= ri) {
      if constexpr (Law::has_history) for (int d = 0; d < 3; ++d) stats.wall_shear(i, w, d) = 0.0;
      return;
    }
    ContactGeometry g;
    g.del = dist * pw.normal;
    g.r = dist;
    g.rinv = 1.0 / dist;
    g.overlap = ri - dist;
    g.reff = ri;
    g.meff = p.mass(i);
    g.vr = load3(p.v, i);
    if constexpr (Law::needs_rotation) g.wr = (ri * g.rinv) * load3(p.omega, i);
    if constexpr (Law::has_rolling) g.wrel = load3(p.omega, i);
    Vec3 s;
    if constexpr (Law::has_history) s = load_spring(stats.wall_shear, i, w);
    const ContactForce c = Law::evaluate(pw.params, dt, g, s, advance);
    if constexpr (Law::has_history) store_spring(stats.wall_shear, i, w, s);
    acc.f += c.f;
    acc.torque -= ri * (g.rinv * cross(g.del, c.ft));
    if constexpr (Ledger) {
      acc.ft += c.ft;
      acc.fd_n += c.fd_n;
      acc.fd_t += c.fd_t;
      acc.td_t -= ri * (g.rinv * cross(g.del, c.fd_t));
    }
    if constexpr (Law::has_rolling) acc.torque += c.torque_roll;
    acc.add_owned(c);
    ++acc.contacts[1];
    if (c.sliding) ++acc.contacts[2];
    const double ratio = g.overlap / (2.0 * ri);
    if (ratio > acc.max_overlap) acc.max_overlap = ratio;
  }
};

}  // namespace repose
