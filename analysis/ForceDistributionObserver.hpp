#pragma once
// P(f): the distribution of normal contact forces f = f_n / <f_n>, normalised by the mean of the
// same configuration, accumulated overall and conditioned on that configuration's coordination
// number z (contacts with the base count, ContactCensus::z_all): high-z (z > z_high) and
// low-z (z < z_low). Every particle-particle contact with a flowing partner counts; wall
// contacts do not. Forces below 0 (an attractive dashpot at the end of a contact) and above
// pf_max are counted apart, so the histogram's normalisation is exact. Under MPI each rank bins
// the contacts its own rows hold, and the counts and the census are summed over the ranks.
#include <Kokkos_Core.hpp>
#include <sstream>
#include <vector>

#include "analysis/AnalysisSpec.hpp"
#include "analysis/ContactReductions.hpp"
#include "analysis/Observer.hpp"
#include "core/ViewIO.hpp"

namespace repose {

template <class Space>
class ForceDistributionObserver final : public Observer<Space> {
 public:
  static constexpr int classes = 3;  // overall, high z, low z
  ForceDistributionObserver(const AnalysisSpec& spec)
      : spec_(spec), counts_("pf_counts", classes, spec.pf_bins + 2), fresh_("pf_sample_counts", classes, spec.pf_bins + 2) {}

  int every() const override { return spec_.pf_every; }
  std::string name() const override { return "pf"; }
  bool needs_scene() const override { return false; }
  std::string describe() const override {
    std::ostringstream o;
    o << "P(f), f = f_n/<f_n> per configuration, " << spec_.pf_bins << " bins on [0, " << spec_.pf_max << "], every "
      << spec_.pf_every << " steps; conditioned on z > " << spec_.z_high << " and z < " << spec_.z_low << " (z with base contacts)";
    return o.str();
  }

  void sample(const SampleView<Space>& s) override {
    Kokkos::Profiling::pushRegion("repose::ForceDistributionObserver");
    const ContactCensus c = census(s);
    if (c.contacts() > 0 && c.mean_normal_force() > 0) {
      const double z = c.z_all();
      const int cls = z > spec_.z_high ? 1 : z < spec_.z_low ? 2 : 0;
      ++configs_[0];
      if (cls) ++configs_[cls];
      histogram(s, 1.0 / c.mean_normal_force(), cls);
      add_sample(counts_, fresh_, s);
    }
    Kokkos::Profiling::popRegion();
  }

  // Histogram counts of class c (0 overall, 1 high z, 2 low z): [below 0, bins..., above pf_max].
  std::vector<long> counts(int c) const {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), counts_);
    std::vector<long> out(spec_.pf_bins + 2);
    for (int b = 0; b < spec_.pf_bins + 2; ++b) out[b] = h(c, b);
    return out;
  }
  long configurations(int c) const { return configs_[c]; }

  void save(Hdf5File& out, const std::string& g) const override {
    out.write(g + "/counts", to_vector(counts_), shape_of(counts_));
    out.write(g + "/configurations", std::vector<std::int64_t>(configs_, configs_ + classes), {classes});
  }
  void load(const Hdf5Reader& in, const std::string& g) override {
    from_vector(counts_, in.doubles(g + "/counts"), in.path() + ": " + g + "/counts");
    const auto c = in.integers(g + "/configurations");
    for (int k = 0; k < classes; ++k) configs_[k] = c.at(k);
  }

  void write(Hdf5File& out) override {
    const int nb = spec_.pf_bins;
    const double w = spec_.pf_max / nb;
    std::vector<double> f(nb);
    for (int b = 0; b < nb; ++b) f[b] = (b + 0.5) * w;
    out.put("/analysis/pf/f", f, {hsize_t(nb)});
    const char* names[classes] = {"overall", "high_z", "low_z"};
    for (int c = 0; c < classes; ++c) {
      const std::vector<long> h = counts(c);
      double total = 0;
      for (long n : h) total += double(n);
      std::vector<double> p(nb);
      for (int b = 0; b < nb; ++b) p[b] = total > 0 ? double(h[b + 1]) / (total * w) : 0.0;
      const std::string g = std::string("/analysis/pf/") + names[c];
      out.put(g, p, {hsize_t(nb)});
      out.put(g + "_configurations", {double(configs_[c])}, {1});
      out.put(g + "_contacts_below_zero_and_above_max", {double(h[0]), double(h[nb + 1])}, {2});
    }
  }

  // Kernels. Public: nvcc does not allow extended lambdas in private member functions.
  void histogram(const SampleView<Space>& s, double inv_mean, int cls) {
    const auto count = s.list.count;
    const auto pf = s.stats.pair_force;
    const auto counts = fresh_;
    const int nb = spec_.pf_bins;
    const double scale = inv_mean * nb / spec_.pf_max;
    Kokkos::parallel_for("repose::pf_histogram", Kokkos::RangePolicy<Space>(0, s.p.n), KOKKOS_LAMBDA(int i) {
      for (int k = 0; k < count(i); ++k) {
        if (pf(i, k, 4) == 0.0) continue;
        const double u = pf(i, k, 3) * scale;
        const int b = u < 0 ? 0 : u >= nb ? nb + 1 : int(u) + 1;
        Kokkos::atomic_add(&counts(0, b), 1L);
        if (cls) Kokkos::atomic_add(&counts(cls, b), 1L);
      }
    });
  }

 private:
  AnalysisSpec spec_;
  Kokkos::View<long**, typename Space::memory_space> counts_;  // (class, [below 0, bins..., above max])
  Kokkos::View<long**, typename Space::memory_space> fresh_;   // the same, of the sample being taken
  long configs_[classes] = {0, 0, 0};
};

}  // namespace repose
