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

template <class Space>
Thermo measure_thermo(const Particles<Space>& p, const ContactStats<Space>& st, const EngineSetup& setup, long step) {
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
  Thermo t;
  t.step = step;
  t.time = step * setup.dt;
  t.n_flowing = int(sum_flowing(p, KOKKOS_LAMBDA(int) { return 1.0; }));
  t.ke_trans = sum_flowing(p, KOKKOS_LAMBDA(int i) {
    return 0.5 * m(i) * (v(i, 0) * v(i, 0) + v(i, 1) * v(i, 1) + v(i, 2) * v(i, 2)); });
  t.ke_rot = sum_flowing(p, KOKKOS_LAMBDA(int i) {
    return 0.2 * m(i) * r(i) * r(i) * (w(i, 0) * w(i, 0) + w(i, 1) * w(i, 1) + w(i, 2) * w(i, 2)); });
  t.pe_grav = sum_flowing(p, KOKKOS_LAMBDA(int i) {
    return -m(i) * (g.x * (x(i, 0) + image(i, 0) * lx) + g.y * (x(i, 1) + image(i, 1) * ly) + g.z * x(i, 2)); });
  const double e_t = sum_flowing(p, KOKKOS_LAMBDA(int i) { return elastic(i, 1); });
  t.elastic = sum_flowing(p, KOKKOS_LAMBDA(int i) { return elastic(i, 0); }) + e_t;
  t.diss_normal = sum_flowing(p, KOKKOS_LAMBDA(int i) { return diss(i, 0); });
  t.diss_tangential = sum_flowing(p, KOKKOS_LAMBDA(int i) { return diss(i, 1); });
  // Energy drawn by tangential forces that is neither stored in the springs nor taken by their
  // dashpots: Coulomb sliding (spring truncation) and the re-rotation of the springs.
  t.diss_sliding = sum_flowing(p, KOKKOS_LAMBDA(int i) { return diss(i, 2); }) - t.diss_tangential - e_t;
  // Each flowing-flowing contact appears in both partners' rows; a base contact in one row only.
  const double cf = sum_flowing(p, KOKKOS_LAMBDA(int i) { return double(contacts(i, 0)); });
  const double cb = sum_flowing(p, KOKKOS_LAMBDA(int i) { return double(contacts(i, 1)); });
  const double cs = sum_flowing(p, KOKKOS_LAMBDA(int i) { return double(contacts(i, 2)); });
  if (t.n_flowing > 0) {
    t.z_flowing = cf / t.n_flowing;
    t.z_all = (cf + cb) / t.n_flowing;
  }
  // Sliding contacts are counted from both sides of a flowing pair too: the fraction is per row entry.
  t.sliding_fraction = (cf + cb) > 0 ? cs / (cf + cb) : 0.0;
  double mo = 0;
  Kokkos::parallel_reduce("repose::max_overlap", Kokkos::RangePolicy<Space>(0, p.n),
      KOKKOS_LAMBDA(int i, double& a) { if (max_overlap(i) > a) a = max_overlap(i); }, Kokkos::Max<double>(mo));
  t.max_overlap = mo;
  Kokkos::Profiling::popRegion();
  return t;
}

}  // namespace repose
