#pragma once
// A multiple-tau correlator per item (particle), averaged over items, on the items' memory space.
// Each item keeps p values per level and component in single precision (the memory that matters
// at 10^6 particles); the sums over items and origins are double precision on the host.
//   Product:           <a(t0 + t) a(t0)>          (velocity autocorrelation)
//   SquareDifference:  <(a(t0 + t) - a(t0))^2>    (mean squared displacement)
//   DifferenceProduct: <da(t0 + t) da(t0)>, da the change since the level's previous value (the
//                      block velocities of DisplacementCorrelator; read out with reduce()).
// Decimating levels keep no running value: the group's first value is still in the level's ring.
#include <Kokkos_Core.hpp>
#include <string>
#include <vector>

#include "analysis/LagSums.hpp"
#include "analysis/MultipleTauSchedule.hpp"
#include "core/Hdf5File.hpp"
#include "core/Hdf5Reader.hpp"
#include "core/ViewIO.hpp"

namespace repose {

enum class CorrelationKind { Product, SquareDifference, DifferenceProduct };

constexpr int max_correlator_levels = 40;

// Per level, the ring slot of the newest value, whether it starts a group of m, and the slot of
// the group's first value (passed to the store kernel by value; a namespace-scope type, as nvcc
// requires for lambda captures).
struct LevelRing {
  int pos[max_correlator_levels];
  int group_start[max_correlator_levels];
  int group_first[max_correlator_levels];
};

template <class Space>
class ParticleCorrelator {
 public:
  using memory_space = typename Space::memory_space;
  using Signal = Kokkos::View<double**, memory_space>;  // (item, component) at one sample

  ParticleCorrelator(const MultipleTauSpec& spec, CorrelationKind kind, int items, int components)
      : schedule_(spec), kind_(kind), items_(items), comps_(components),
        values_("correlator_values", items, components, spec.levels, spec.points),
        pending_("correlator_pending", spec.average ? items : 0, components, spec.levels),
        sums_(components, schedule_.slots()) {}

  const MultipleTauSchedule& schedule() const { return schedule_; }
  int components() const { return comps_; }
  int items() const { return items_; }
  std::size_t bytes_per_item() const {
    const auto& s = schedule_.spec();
    return sizeof(float) * comps_ * s.levels * (s.points + (s.average ? 1 : 0));
  }

  // Takes one sample of every item's signal and correlates it with the stored past.
  void push(const Signal& signal) {
    Kokkos::Profiling::pushRegion("repose::ParticleCorrelator::push");
    const int fed = schedule_.levels_fed();
    store(signal, fed);
    const auto tasks = schedule_.tasks(fed);
    const auto out = reduce(tasks, kind_);
    for (std::size_t t = 0; t < tasks.size(); ++t)
      sums_.add(tasks[t].level * schedule_.spec().points + tasks[t].slot, [&](int c) { return out[t * comps_ + c]; });
    schedule_.advance();
    Kokkos::Profiling::popRegion();
  }

  // Lags (in samples) that have at least one origin, and the correlation of component c there.
  std::vector<long> lags() const { return collect<long>([&](int l, int j, int) { return schedule_.lag(l, j); }); }
  std::vector<double> values(int c) const { return collect<double>([&](int, int, int s) { return sums_.mean(c, s, items_); }); }
  std::vector<double> origins() const { return collect<double>([&](int, int, int s) { return double(sums_.count(s)); }); }

  void save(Hdf5File& out, const std::string& g) const {
    out.write(g + "/values", to_vector(values_), shape_of(values_));
    if (schedule_.spec().average) out.write(g + "/pending", to_vector(pending_), shape_of(pending_));
    sums_.save(out, g);
    out.write(g + "/samples", std::vector<std::int64_t>{schedule_.samples()}, {1});
  }
  void load(const Hdf5Reader& in, const std::string& g) {
    from_vector(values_, in.doubles(g + "/values"), in.path() + ": " + g + "/values");
    if (schedule_.spec().average) from_vector(pending_, in.doubles(g + "/pending"), in.path() + ": " + g + "/pending");
    sums_.load(in, g);
    schedule_.restore(in.integers(g + "/samples").at(0));
  }

  // Kernels. Public: nvcc does not allow extended lambdas in private member functions.
  // Pushes the new sample through the levels it feeds: level l + 1 gets the mean (or the first)
  // of each m consecutive level-l values.
  void store(const Signal& signal, int fed) {
    LevelRing ring;
    const int m = schedule_.spec().combine;
    for (int l = 0; l < fed; ++l) {
      const long k = schedule_.count_after(l) - 1;
      ring.pos[l] = schedule_.ring(k);
      ring.group_start[l] = (k % m) == 0;
      ring.group_first[l] = schedule_.ring(k - k % m);
    }
    const bool average = schedule_.spec().average;
    const int comps = comps_;
    const double inv_m = 1.0 / m;
    const auto values = values_;
    const auto pending = pending_;
    Kokkos::parallel_for("repose::correlator_store", Kokkos::RangePolicy<Space>(0, items_), KOKKOS_LAMBDA(int i) {
      for (int c = 0; c < comps; ++c) {
        double v = signal(i, c);
        for (int l = 0; l < fed; ++l) {
          values(i, c, l, ring.pos[l]) = float(v);
          if (average) {
            const double sum = (ring.group_start[l] ? 0.0 : double(pending(i, c, l))) + v;
            pending(i, c, l) = float(sum);
            v = sum * inv_m;  // used only if level l + 1 is fed now (the group is complete)
          } else {
            v = values(i, c, l, ring.group_first[l]);
          }
        }
      }
    });
  }

  // For each task and component, the readout summed over items: out[task * components + c].
  std::vector<double> reduce(const std::vector<LagTask>& tasks, CorrelationKind kind) const {
    const int nt = int(tasks.size()), comps = comps_, n = items_, p = schedule_.spec().points;
    if (nt == 0) return {};
    Kokkos::View<int* [3], memory_space> task("correlator_tasks", nt);
    auto task_h = Kokkos::create_mirror_view(task);
    for (int t = 0; t < nt; ++t) { task_h(t, 0) = tasks[t].level; task_h(t, 1) = tasks[t].now; task_h(t, 2) = tasks[t].then; }
    Kokkos::deep_copy(task, task_h);
    Kokkos::View<double*, memory_space> out("correlator_out", std::size_t(nt) * comps);
    const auto values = values_;
    using Team = typename Kokkos::TeamPolicy<Space>::member_type;
    Kokkos::parallel_for("repose::correlator_lags", Kokkos::TeamPolicy<Space>(nt * comps, Kokkos::AUTO),
        KOKKOS_LAMBDA(const Team& team) {
          const int t = team.league_rank() / comps, c = team.league_rank() % comps;
          const int l = task(t, 0), now = task(t, 1), then = task(t, 2);
          const int now_1 = (now + p - 1) % p, then_1 = (then + p - 1) % p;
          double sum = 0;
          Kokkos::parallel_reduce(Kokkos::TeamThreadRange(team, n), [&](int i, double& s) {
            const double a = values(i, c, l, now), b = values(i, c, l, then);
            if (kind == CorrelationKind::Product) s += a * b;
            else if (kind == CorrelationKind::SquareDifference) s += (a - b) * (a - b);
            else s += (a - double(values(i, c, l, now_1))) * (b - double(values(i, c, l, then_1)));
          }, sum);
          Kokkos::single(Kokkos::PerTeam(team), [&]() { out(t * comps + c) = sum; });
        });
    auto out_h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
    return std::vector<double>(out_h.data(), out_h.data() + out_h.size());
  }

 private:
  template <class T, class F>
  std::vector<T> collect(F value) const {
    std::vector<T> out;
    const int p = schedule_.spec().points;
    for (int l = 0; l < schedule_.spec().levels; ++l)
      for (int j = schedule_.first_slot(l); j < p; ++j)
        if (sums_.count(l * p + j) > 0) out.push_back(value(l, j, l * p + j));
    return out;
  }

  MultipleTauSchedule schedule_;
  CorrelationKind kind_;
  int items_, comps_;
  Kokkos::View<float****, memory_space> values_;  // (item, component, level, ring slot)
  Kokkos::View<float***, memory_space> pending_;  // running sum of the group of m (averaging only)
  LagSums sums_;
};

}  // namespace repose
