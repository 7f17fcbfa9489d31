#pragma once
// Reductions over the particles for the log line and the energy ledger.
#include <Kokkos_Core.hpp>

#include "core/ContactLoop.hpp"
#include "core/EngineSetup.hpp"

namespace repose {

template <class Space, class F>
double sum_flowing(const Particles<Space>& p, F term) {
  double s = 0;
  const auto flag = p.flag;
  Kokkos::parallel_reduce("repose::thermo_sum", Kokkos::RangePolicy<Space>(0, p.n),
      KOKKOS_LAMBDA(int i, double& acc) { if (flag(i) != Frozen) acc += term(i); }, s);
  return s;
}

// The sums behind a Thermo line, over this process's particles; a decomposed run adds them up
// over all ranks (sum[] by MPI_SUM, max_overlap by MPI_MAX) before finish_thermo().
struct ThermoSums {
  enum { n_flowing, ke_trans, ke_rot, pe_grav, elastic_n, elastic_t, diss_n, diss_t, diss_all,
         contacts_flowing, contacts_base, contacts_sliding, mass, px, py, pz, count };
  double sum[count] = {};
  double max_overlap = 0;
};

template <class Space>
ThermoSums thermo_sums(const Particles<Space>& p, const ContactStats<Space>& st, const EngineSetup& setup) {
  Kokkos::Profiling::pushRegion("repose::thermo");
  // One declaration each: every auto in a declaration must deduce the same type (nvcc insists).
  const auto v = p.v, w = p.omega, x = p.x;
  const auto m = p.mass, r = p.radius;
  const auto image = p.image;
  const auto elastic = st.elastic;
  const auto diss = st.dissipated;
  const auto max_overlap = st.max_overlap;
  const auto contacts = st.contacts;
  const Vec3 g = setup.gravity.vector();
  const double lx = setup.box.length(0), ly = setup.box.length(1);
  ThermoSums t;
  using S = ThermoSums;
  t.sum[S::n_flowing] = sum_flowing(p, KOKKOS_LAMBDA(int) { return 1.0; });
  t.sum[S::ke_trans] = sum_flowing(p, KOKKOS_LAMBDA(int i) {
    return 0.5 * m(i) * (v(i, 0) * v(i, 0) + v(i, 1) * v(i, 1) + v(i, 2) * v(i, 2)); });
  t.sum[S::ke_rot] = sum_flowing(p, KOKKOS_LAMBDA(int i) {
    return 0.2 * m(i) * r(i) * r(i) * (w(i, 0) * w(i, 0) + w(i, 1) * w(i, 1) + w(i, 2) * w(i, 2)); });
  t.sum[S::pe_grav] = sum_flowing(p, KOKKOS_LAMBDA(int i) {
    return -m(i) * (g.x * (x(i, 0) + image(i, 0) * lx) + g.y * (x(i, 1) + image(i, 1) * ly) + g.z * x(i, 2)); });
  t.sum[S::elastic_n] = sum_flowing(p, KOKKOS_LAMBDA(int i) { return elastic(i, 0); });
  t.sum[S::elastic_t] = sum_flowing(p, KOKKOS_LAMBDA(int i) { return elastic(i, 1); });
  t.sum[S::diss_n] = sum_flowing(p, KOKKOS_LAMBDA(int i) { return diss(i, 0); });
  t.sum[S::diss_t] = sum_flowing(p, KOKKOS_LAMBDA(int i) { return diss(i, 1); });
  t.sum[S::diss_all] = sum_flowing(p, KOKKOS_LAMBDA(int i) { return diss(i, 2); });
  t.sum[S::contacts_flowing] = sum_flowing(p, KOKKOS_LAMBDA(int i) { return double(contacts(i, 0)); });
  t.sum[S::contacts_base] = sum_flowing(p, KOKKOS_LAMBDA(int i) { return double(contacts(i, 1)); });
  t.sum[S::contacts_sliding] = sum_flowing(p, KOKKOS_LAMBDA(int i) { return double(contacts(i, 2)); });
  t.sum[S::mass] = sum_flowing(p, KOKKOS_LAMBDA(int i) { return m(i); });
  t.sum[S::px] = sum_flowing(p, KOKKOS_LAMBDA(int i) { return m(i) * v(i, 0); });
  t.sum[S::py] = sum_flowing(p, KOKKOS_LAMBDA(int i) { return m(i) * v(i, 1); });
  t.sum[S::pz] = sum_flowing(p, KOKKOS_LAMBDA(int i) { return m(i) * v(i, 2); });
  double mo = 0;
  Kokkos::parallel_reduce("repose::max_overlap", Kokkos::RangePolicy<Space>(0, p.n),
      KOKKOS_LAMBDA(int i, double& a) { if (max_overlap(i) > a) a = max_overlap(i); }, Kokkos::Max<double>(mo));
  t.max_overlap = mo;
  Kokkos::Profiling::popRegion();
  return t;
}

inline Thermo finish_thermo(const ThermoSums& t, long step, double dt) {
  using S = ThermoSums;
  Thermo th;
  th.step = step;
  th.time = step * dt;
  th.n_flowing = int(t.sum[S::n_flowing]);
  th.ke_trans = t.sum[S::ke_trans];
  th.ke_rot = t.sum[S::ke_rot];
  th.pe_grav = t.sum[S::pe_grav];
  th.elastic = t.sum[S::elastic_n] + t.sum[S::elastic_t];
  th.diss_normal = t.sum[S::diss_n];
  th.diss_tangential = t.sum[S::diss_t];
  // Energy drawn by tangential forces that is neither stored in the springs nor taken by their
  // dashpots: Coulomb sliding (spring truncation) and the re-rotation of the springs.
  th.diss_sliding = t.sum[S::diss_all] - t.sum[S::diss_t] - t.sum[S::elastic_t];
  // Each flowing-flowing contact appears in both partners' rows; a base contact in one row only.
  const double cf = t.sum[S::contacts_flowing], cb = t.sum[S::contacts_base], cs = t.sum[S::contacts_sliding];
  if (th.n_flowing > 0) {
    th.z_flowing = cf / th.n_flowing;
    th.z_all = (cf + cb) / th.n_flowing;
  }
  // Sliding contacts are counted from both sides of a flowing pair too: the fraction is per row entry.
  th.sliding_fraction = (cf + cb) > 0 ? cs / (cf + cb) : 0.0;
  th.max_overlap = t.max_overlap;
  if (t.sum[S::mass] > 0) {
    th.vx = t.sum[S::px] / t.sum[S::mass];
    th.vy = t.sum[S::py] / t.sum[S::mass];
    th.vz = t.sum[S::pz] / t.sum[S::mass];
  }
  return th;
}

template <class Space>
Thermo measure_thermo(const Particles<Space>& p, const ContactStats<Space>& st, const EngineSetup& setup, long step) {
  return finish_thermo(thermo_sums(p, st, setup), step, setup.dt);
}

}  // namespace repose
