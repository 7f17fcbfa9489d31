#pragma once
// Mean squared displacement and velocity autocorrelation per particle, averaged over particles,
// from one compact multiple-tau store of decimated displacements.
//
// The compact store of decimated values of analysis/MultipleTauSchedule.hpp, per particle and
// component: p + (L - 1)(p - p/m) floats, half of p L.
// Levels >= thin_level (spec.thin > 1) hold only the items whose number (in id order over every
// rank) is a multiple of `thin`, and average over those: a fixed subsample, stratified in id.
//   MSD(t) = <(r(t0 + t) - r(t0))^2>, every level (decimated: unbiased for any process).
//   C(t)   = <v(t0 + t) v(t0)>: level 0 from the last p sampled velocities (exact); level l >= 1
//            from block velocities, the displacement between consecutive level-l values over
//            their time apart m^l dt_s: the time average of v over the block (for a displacement
//            integrated from the sampled v by the rectangle rule, exactly the mean of the block's
//            samples, Ramirez et al.'s block average). Block lags: j = p/m .. p-2.
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/LagSums.hpp"
#include "analysis/MultipleTauSchedule.hpp"
#include "core/Hdf5File.hpp"
#include "core/Hdf5Reader.hpp"
#include "core/ViewIO.hpp"
#include "parallel/RankShare.hpp"

namespace repose {

// One correlation to evaluate: readout 0 = MSD, 1 = block velocities, 2 = sampled velocities.
struct StoreTask {
  int readout, level, slot;
};

// The items a thinned level keeps: numbers first + i that are multiples of `thin`, in rows.
struct ThinnedRows {
  int first, thin, first_row;
  IdBlock block;  // the rows as an id block (this rank's rows of all of them)

  ThinnedRows(const IdBlock& items, int thin) : first(items.first), thin(thin), first_row((items.first + thin - 1) / thin) {
    block = items;
    block.first = first_row;
    block.items = (items.first + items.items + thin - 1) / thin - first_row;
    block.total = (items.total + thin - 1) / thin;
  }
  KOKKOS_INLINE_FUNCTION int item(int row) const { return (first_row + row) * thin - first; }
  KOKKOS_INLINE_FUNCTION int row(int item) const { return (first + item) / thin - first_row; }
  KOKKOS_INLINE_FUNCTION bool keeps(int item) const { return (first + item) % thin == 0; }
};

template <class Space>
class DisplacementCorrelator {
 public:
  using memory_space = typename Space::memory_space;
  using Signal = Kokkos::View<double**, memory_space>;  // (item, component) at one sample

  // `share`: this rank's items of all those averaged over (parallel/RankShare.hpp).
  DisplacementCorrelator(const MultipleTauSpec& spec, const IdBlock& share, int components, double dt_sample)
      : schedule_(spec), share_(share), rows_(share, spec.thin), items_(share.items), comps_(components), dt_sample_(dt_sample),
        recent_("store_recent", items_, components, spec.points),
        older_("store_older", items_, components, spec.first_thinned() - 1, spec.points - spec.points / spec.combine),
        thinned_("store_thinned", rows_.block.items, components, spec.levels - spec.first_thinned(), spec.points - spec.points / spec.combine),
        velocity_("store_velocity", items_, components, spec.points),
        msd_(components, schedule_.slots()), vacf_(components, schedule_.slots()) {}
  DisplacementCorrelator(const MultipleTauSpec& spec, int items, int components, double dt_sample)
      : DisplacementCorrelator(spec, IdBlock::whole(items), components, dt_sample) {}

  const MultipleTauSchedule& schedule() const { return schedule_; }
  // This rank's store.
  std::size_t bytes() const { return sizeof(float) * (recent_.size() + older_.size() + thinned_.size() + velocity_.size()); }

  void push(const Signal& displacement, const Signal& velocity) {
    Kokkos::Profiling::pushRegion("repose::DisplacementCorrelator::push");
    const StoreLayout st = schedule_.layout();
    store(st, displacement, velocity);
    const auto tasks = due(st);
    auto out = reduce(st, tasks);
    sum_over(out, share_.ranks);
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      LagSums& sums = tasks[t].readout == 0 ? msd_ : vacf_;
      sums.add(sums_index(tasks[t].level, tasks[t].slot), [&](int c) { return out[t * comps_ + c]; });
    }
    schedule_.advance();
    Kokkos::Profiling::popRegion();
  }

  std::vector<long> msd_lags() const { return collect<long>(msd_, 1, [&](int l, int j, int) { return schedule_.lag(l, j); }); }
  std::vector<double> msd(int c) const { return collect<double>(msd_, 1, [&](int l, int, int s) { return msd_.mean(c, s, averaged(l)); }); }
  std::vector<double> msd_origins() const { return collect<double>(msd_, 1, [&](int, int, int s) { return double(msd_.count(s)); }); }
  std::vector<long> vacf_lags() const { return collect<long>(vacf_, 2, [&](int l, int j, int) { return schedule_.lag(l, j); }); }
  std::vector<double> vacf(int c) const {
    return collect<double>(vacf_, 2, [&](int l, int, int s) {
      const double block = l == 0 ? 1.0 : schedule_.stride(l) * dt_sample_;  // displacement -> velocity
      return vacf_.mean(c, s, averaged(l)) / (block * block);
    });
  }
  std::vector<double> vacf_origins() const { return collect<double>(vacf_, 2, [&](int, int, int s) { return double(vacf_.count(s)); }); }

  // Collective under MPI (every rank, before save() on rank 0): every rank's rows of the store,
  // in id order, onto rank 0.
  void collect() {
    if (share_.ranks.size > 1) whole_ = WholeStore{gather_to_root(to_vector(recent_), share_.ranks),
                                         gather_to_root(to_vector(older_), share_.ranks),
                                         gather_to_root(to_vector(thinned_), share_.ranks),
                                         gather_to_root(to_vector(velocity_), share_.ranks)};
  }
  void save(Hdf5File& out, const std::string& g) const {
    const bool shared = share_.ranks.size > 1;
    out.write(g + "/recent", shared ? whole_.recent : to_vector(recent_), whole_shape(recent_));
    out.write(g + "/older", shared ? whole_.older : to_vector(older_), whole_shape(older_));
    out.write(g + "/thinned", shared ? whole_.thinned : to_vector(thinned_), whole_shape(thinned_, rows_.block));
    out.write(g + "/velocity", shared ? whole_.velocity : to_vector(velocity_), whole_shape(velocity_));
    msd_.save(out, g + "/msd");
    vacf_.save(out, g + "/vacf");
    out.write(g + "/samples", std::vector<std::int64_t>{schedule_.samples()}, {1});
    whole_ = {};  // released once written
  }
  // Every rank reads its rows (a checkpoint written on any number of ranks).
  void load(const Hdf5Reader& in, const std::string& g) {
    const auto rows = [&](const auto& view, const std::string& name, const IdBlock& block) {
      const std::string what = in.path() + ": " + g + name;
      const auto written = in.has(g + name) ? in.shape(g + name) : std::vector<hsize_t>{}, expected = whole_shape(view, block);
      if (written.size() != expected.size() || !std::equal(written.begin() + 1, written.end(), expected.begin() + 1))
        throw std::runtime_error(what + " was written with other msd_points, msd_combine, msd_levels, msd_thin_level or msd_thin");
      from_vector(view, block_rows(in.doubles(g + name), block, what), what);
    };
    rows(recent_, "/recent", share_);
    rows(older_, "/older", share_);
    rows(thinned_, "/thinned", rows_.block);
    rows(velocity_, "/velocity", share_);
    msd_.load(in, g + "/msd");
    vacf_.load(in, g + "/vacf");
    schedule_.restore(in.integers(g + "/samples").at(0));
  }

  // V_l[newest_l - j] of item i, component c, at a sample that feeds level l.
  // (Levels >= thinned_from only for the items rows keeps.)
  struct Reader {
    Kokkos::View<float***, memory_space> recent;
    Kokkos::View<float****, memory_space> older, thinned;
    StoreLayout st;
    ThinnedRows rows;
    int thinned_from;
    KOKKOS_INLINE_FUNCTION double operator()(int i, int c, int l, long j) const {
      const int slot = st.find(l, j);
      if (l == 0) return recent(i, c, slot);
      return l < thinned_from ? older(i, c, l - 1, slot) : thinned(rows.row(i), c, l - thinned_from, slot);
    }
  };

  // Kernels. Public: nvcc does not allow extended lambdas in private member functions.
  // The sample enters level 0; each fed level passes the value leaving its window up one level.
  void store(const StoreLayout& st, const Signal& displacement, const Signal& velocity) {
    const auto recent = recent_, vel = velocity_;
    const auto older = older_, thinned = thinned_;
    const ThinnedRows rows = rows_;
    const int comps = comps_, thinned_from = schedule_.spec().first_thinned();
    Kokkos::parallel_for("repose::displacement_store", Kokkos::RangePolicy<Space>(0, items_), KOKKOS_LAMBDA(int i) {
      const int fed = rows.keeps(i) ? st.fed : (st.fed < thinned_from ? st.fed : thinned_from);
      for (int c = 0; c < comps; ++c) {
        const int s0 = st.entry0();
        vel(i, c, s0) = float(velocity(i, c));
        float carry = recent(i, c, s0);
        recent(i, c, s0) = float(displacement(i, c));
        for (int l = 1; l < fed; ++l) {
          float& slot = l < thinned_from ? older(i, c, l - 1, st.entry(l)) : thinned(rows.row(i), c, l - thinned_from, st.entry(l));
          const float leaving = slot;
          slot = carry;
          carry = leaving;
        }
      }
    });
  }

  // For each task and component, the readout summed over items: out[task * components + c].
  std::vector<double> reduce(const StoreLayout& st, const std::vector<StoreTask>& tasks) const {
    const int nt = int(tasks.size()), comps = comps_, n = items_;
    if (nt == 0) return {};
    Kokkos::View<int* [3], memory_space> task("store_tasks", nt);
    auto task_h = Kokkos::create_mirror_view(task);
    for (int t = 0; t < nt; ++t) { task_h(t, 0) = tasks[t].readout; task_h(t, 1) = tasks[t].level; task_h(t, 2) = tasks[t].slot; }
    Kokkos::deep_copy(task, task_h);
    Kokkos::View<double*, memory_space> out("store_out", std::size_t(nt) * comps);
    const int thinned_from = schedule_.spec().first_thinned(), kept = rows_.block.items;
    const Reader at{recent_, older_, thinned_, st, rows_, thinned_from};
    const auto vel = velocity_;
    using Team = typename Kokkos::TeamPolicy<Space>::member_type;
    Kokkos::parallel_for("repose::displacement_lags", Kokkos::TeamPolicy<Space>(nt * comps, Kokkos::AUTO),
        KOKKOS_LAMBDA(const Team& team) {
          const int t = team.league_rank() / comps, c = team.league_rank() % comps;
          const int readout = task(t, 0), l = task(t, 1), j = task(t, 2);
          const int now = int(st.newest[0] % st.p), then = int((st.newest[0] - j) % st.p);
          const bool thin = readout != 2 && l >= thinned_from;  // over the kept items only
          double sum = 0;
          Kokkos::parallel_reduce(Kokkos::TeamThreadRange(team, thin ? kept : n), [&](int k, double& s) {
            const int i = thin ? at.rows.item(k) : k;
            if (readout == 2) { s += double(vel(i, c, now)) * vel(i, c, then); return; }
            const double a = at(i, c, l, 0), b = at(i, c, l, j);
            if (readout == 0) s += (a - b) * (a - b);
            else s += (a - at(i, c, l, 1)) * (b - at(i, c, l, j + 1));
          }, sum);
          Kokkos::single(Kokkos::PerTeam(team), [&]() { out(t * comps + c) = sum; });
        });
    auto out_h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
    return std::vector<double>(out_h.data(), out_h.data() + out_h.size());
  }

 private:
  int sums_index(int level, int j) const { return level * schedule_.spec().points + j; }
  // The number of items a level averages over (on every rank).
  int averaged(int level) const { return schedule_.spec().thinned(level) ? rows_.block.total : share_.total; }

  // The correlations due at this sample: lags whose older end (and, for blocks, the value before
  // it) has been received.
  std::vector<StoreTask> due(const StoreLayout& st) const {
    std::vector<StoreTask> out;
    for (const auto& [l, j] : schedule_.due(st)) {
      out.push_back({0, l, j});
      if (l == 0) out.push_back({2, 0, j});
      else if (j <= st.p - 2 && j + 1 <= st.newest[l]) out.push_back({1, l, j});
    }
    return out;
  }

  // value(level, slot, sums index) for every (level, slot) of `sums` with an origin; levels >= 1
  // end at slot p - last_gap (1: MSD, 2: block velocities).
  template <class T, class F>
  std::vector<T> collect(const LagSums& sums, int last_gap, F value) const {
    std::vector<T> out;
    const int p = schedule_.spec().points;
    for (int l = 0; l < schedule_.spec().levels; ++l)
      for (int j = schedule_.first_slot(l); j <= (l == 0 ? p - 1 : p - last_gap); ++j)
        if (sums.count(l * p + j) > 0) out.push_back(value(l, j, l * p + j));
    return out;
  }

  // The shape of a store View with every rank's items.
  template <class View>
  std::vector<hsize_t> whole_shape(const View& v, const IdBlock& rows) const {
    auto shape = shape_of(v);
    shape[0] = hsize_t(rows.total);
    return shape;
  }
  template <class View>
  std::vector<hsize_t> whole_shape(const View& v) const { return whole_shape(v, share_); }

  MultipleTauSchedule schedule_;
  IdBlock share_;
  ThinnedRows rows_;
  int items_, comps_;
  double dt_sample_;
  Kokkos::View<float***, memory_space> recent_;   // level 0: the last p displacements (item, component, slot)
  Kokkos::View<float****, memory_space> older_;   // levels 1 .. thinned_from - 1: their p - p/m older values
  Kokkos::View<float****, memory_space> thinned_; // levels >= thinned_from: the same, for the kept items (row, ...)
  Kokkos::View<float***, memory_space> velocity_; // the last p sampled velocities
  LagSums msd_, vacf_;                            // (component, level * p + slot), summed over the ranks
  struct WholeStore { std::vector<double> recent, older, thinned, velocity; };
  mutable WholeStore whole_;  // under MPI: collect()'s rows of every rank (on rank 0)
};

}  // namespace repose
