#pragma once
// Sums over the contacts recorded by the engine's last step (each contact once: the row that owns
// it, see ContactStats::pair_force), and the instantaneous coordination number they give; and how
// an observer adds one sample's sums to its totals, over the ranks when the sample is local.
#include <Kokkos_Core.hpp>
#include <vector>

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

// The census of the whole scene: from a local view (under MPI) this rank's, summed over the ranks.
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
  if (!s.whole) {
    std::vector<double> sums{c.flowing_pairs, c.base_pairs, c.normal_force_sum, n};
    sum_over(sums, s.ranks);
    c.flowing_pairs = sums[0];
    c.base_pairs = sums[1];
    c.normal_force_sum = sums[2];
    n = sums[3];
  }
  c.n_flowing = int(n);
  return c;
}

// total += fresh, element by element, where fresh holds one sample's sums over the view's
// particles or contacts: from a local view they are first summed over the ranks, so every rank
// holds the whole scene's totals. fresh is cleared for the next sample.
template <class Space, class View>
void add_sample(const View& total, const View& fresh, const SampleView<Space>& s) {
  using T = typename View::non_const_value_type;
  const auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), fresh);
  const auto t = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), total);
  std::vector<T> sums(f.data(), f.data() + f.span());
  if (!s.whole) sum_over(sums, s.ranks);
  for (std::size_t k = 0; k < sums.size(); ++k) t.data()[k] += sums[k];
  Kokkos::deep_copy(total, t);
  Kokkos::deep_copy(fresh, T(0));
}

}  // namespace repose
