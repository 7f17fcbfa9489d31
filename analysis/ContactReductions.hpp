#pragma once
// Sums over the contacts recorded by the engine's last step (each contact once: the row that owns
// it, see ContactStats::pair_force), and the instantaneous coordination number they give.
#include <Kokkos_Core.hpp>

#include "core/SampleView.hpp"

namespace repose {

// term(i, k, j) summed over the owned contacts (i, neigh(i, k) = j) of the sample.
template <class Space, class Term>
double sum_contacts(const SampleView<Space>& s, Term term) {
  const auto count = s.list.count;
  const auto neigh = s.list.neigh;
  const auto pf = s.stats.pair_force;
  double sum = 0;
  Kokkos::parallel_reduce("repose::sum_contacts", Kokkos::RangePolicy<Space>(0, s.p.n), KOKKOS_LAMBDA(int i, double& acc) {
    for (int k = 0; k < count(i); ++k)
      if (pf(i, k, 4) != 0.0) acc += term(i, k, neigh(i, k));
  }, sum);
  return sum;
}

struct ContactCensus {
  double flowing_pairs = 0, base_pairs = 0, normal_force_sum = 0;
  int n_flowing = 0;
  // Contacts per flowing particle: a flowing-flowing pair counts for both, a base pair for one.
  double z_all() const { return n_flowing ? (2 * flowing_pairs + base_pairs) / n_flowing : 0.0; }
  double z_flowing() const { return n_flowing ? 2 * flowing_pairs / n_flowing : 0.0; }
  double contacts() const { return flowing_pairs + base_pairs; }
  double mean_normal_force() const { return contacts() > 0 ? normal_force_sum / contacts() : 0.0; }
};

template <class Space>
ContactCensus census(const SampleView<Space>& s) {
  const auto flag = s.p.flag;
  const auto pf = s.stats.pair_force;
  ContactCensus c;
  c.flowing_pairs = sum_contacts(s, KOKKOS_LAMBDA(int, int, int j) { return flag(j) == Frozen ? 0.0 : 1.0; });
  c.base_pairs = sum_contacts(s, KOKKOS_LAMBDA(int, int, int j) { return flag(j) == Frozen ? 1.0 : 0.0; });
  c.normal_force_sum = sum_contacts(s, KOKKOS_LAMBDA(int i, int k, int) { return pf(i, k, 3); });
  double n = 0;
  Kokkos::parallel_reduce("repose::count_flowing", Kokkos::RangePolicy<Space>(0, s.p.n),
      KOKKOS_LAMBDA(int i, double& acc) { acc += flag(i) == Frozen ? 0.0 : 1.0; }, n);
  c.n_flowing = int(n);
  return c;
}

}  // namespace repose
