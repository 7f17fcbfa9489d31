#pragma once
// Mean squared displacements and velocity autocorrelations of the flowing particles, on the fly
// (physics.md definitions), components x, y, z:
//   MSD_z = <(z(t0+t) - z(t0))^2>, MSD_y likewise with the unwrapped y. x carries the mean flow,
//   so MSD_x is that of the non-affine displacement: the integral of v_x - u_x(z) over the
//   sample interval (rectangle rule), u_x(z) the mass-weighted mean of the depth bin at that sample.
//   C_a(t) = <v_a(t0+t) v_a(t0)> for y and z, and for v_x - u_x(z).
// Both come from one DisplacementCorrelator (C(t) beyond level 0 from block displacements).
// Under MPI each rank keeps its id block's particles (parallel/RankShare.hpp), routed to it from
// their ranks at each sample; the depth bins' mean flow is summed over the ranks.
#include <Kokkos_Core.hpp>
#include <sstream>

#include "analysis/AnalysisSpec.hpp"
#include "analysis/DepthBins.hpp"
#include "analysis/ItemIndex.hpp"
#include "analysis/Observer.hpp"
#include "analysis/DisplacementCorrelator.hpp"

namespace repose {

template <class Space>
class DynamicsObserver final : public Observer<Space> {
 public:
  using memory_space = typename Space::memory_space;

  DynamicsObserver(const AnalysisSpec& spec, const SampleView<Space>& first, double dt)
      : every_(spec.correlate_every), dt_sample_(spec.correlate_every * dt), index_(first.p, first.ranks),
        bins_(DepthBins::covering(first.p, spec.bin_width)),
        corr_(spec.displacement, index_.block, 3, dt_sample_),
        origin_("msd_origin", index_.items(), 3), msd_signal_("msd_signal", index_.items(), 3),
        vacf_signal_("vacf_signal", index_.items(), 3), flow_("bin_flow", bins_.count, 2),
        starts_(block_starts(index_.block)) {}

  int every() const override { return every_; }
  // This rank's share: all of it on one process.
  std::size_t bytes_per_particle() const override {
    const IdBlock& b = index_.block;
    return b.total ? (corr_.bytes() + sizeof(double) * 3 * b.items) / b.total : 0;  // + origins, non-affine x
  }
  std::string name() const override { return "msd+vacf"; }
  bool needs_scene() const override { return false; }
  std::string describe() const override {
    const auto& schedule = corr_.schedule();
    const auto& spec = schedule.spec();
    std::ostringstream o;
    o << "MSD (x non-affine, y, z) and C(t) (v_x - u_x(z), v_y, v_z) of " << index_.block.total << " flowing particles every "
      << every_ << " steps" << describe_share(index_.block) << "; multiple-tau p = " << spec.points << ", m = " << spec.combine << ", " << spec.levels
      << " levels (longest lag " << schedule.lag(spec.levels - 1, spec.points - 1) * dt_sample_
      << "), decimated displacements, C(t) beyond lag p from block displacements" << schedule.thinning(dt_sample_, "particles")
      << "; u_x(z) in bins of " << bins_.width;
    return o.str();
  }

  void sample(const SampleView<Space>& s) override {
    Kokkos::Profiling::pushRegion("repose::DynamicsObserver");
    const SampleView<Space> mine = s.whole ? s : own_block(s);
    mean_flow(mine);
    if (!s.whole) {  // each rank binned its block: the sums over the ranks cover every flowing particle
      std::vector<double> flow = to_vector(flow_);
      sum_over(flow, index_.block.ranks);
      from_vector(flow_, flow, "bin flow");
    }
    signals(mine);
    corr_.push(msd_signal_, vacf_signal_);
    ++samples_;
    Kokkos::Profiling::popRegion();
  }

  const DisplacementCorrelator<Space>& correlator() const { return corr_; }
  const DepthBins& bins() const { return bins_; }

  void collect() override {
    corr_.collect();
    if (index_.block.ranks.size > 1) whole_origin_ = gather_to_root(to_vector(origin_), index_.block.ranks);
  }
  void save(Hdf5File& out, const std::string& g) const override {
    corr_.save(out, g + "/dynamics");
    out.write(g + "/origin", index_.block.ranks.size > 1 ? whole_origin_ : to_vector(origin_),
              {hsize_t(index_.block.total), 3});
    whole_origin_ = {};
    out.write(g + "/bins", bins_.as_vector(), {3});
    out.write(g + "/samples", std::vector<std::int64_t>{samples_}, {1});
  }
  void load(const Hdf5Reader& in, const std::string& g) override {
    corr_.load(in, g + "/dynamics");
    const std::string what = in.path() + ": " + g + "/origin";
    from_vector(origin_, block_rows(in.doubles(g + "/origin"), index_.block, what), what);
    bins_ = DepthBins::from_vector(in.doubles(g + "/bins"));
    flow_ = decltype(flow_)("bin_flow", bins_.count, 2);
    samples_ = in.integers(g + "/samples").at(0);
  }

  void write(Hdf5File& out) override {
    write_correlator(out, "/analysis/msd", corr_.msd_lags(), corr_.msd_origins(), [&](int c) { return corr_.msd(c); });
    write_correlator(out, "/analysis/vacf", corr_.vacf_lags(), corr_.vacf_origins(), [&](int c) { return corr_.vacf(c); });
  }

  // Kernels. Public: nvcc does not allow extended lambdas in private member functions.
  // Mass and x-momentum of the flowing particles per depth bin.
  void mean_flow(const SampleView<Space>& s) {
    const auto flow = flow_;
    const auto x = s.p.x, v = s.p.v;
    const auto m = s.p.mass;
    const auto flag = s.p.flag;
    const DepthBins bins = bins_;
    Kokkos::deep_copy(flow, 0.0);
    const int n = s.p.n;
    // One thread per bin, the particles in index order: the same sums bit for bit however the
    // threads are scheduled (atomic adds would sum in the order the threads reach a bin).
    Kokkos::parallel_for("repose::bin_mean_flow", Kokkos::RangePolicy<Space>(0, bins.count), KOKKOS_LAMBDA(int b) {
      for (int i = 0; i < n; ++i) {
        if (flag(i) == Frozen || bins.of(x(i, 2)) != b) continue;
        flow(b, 0) += m(i);
        flow(b, 1) += m(i) * v(i, 0);
      }
    });
  }

  // From a local view under MPI: the sample with this rank's id block of flowing particles in
  // place of its own particles (the fields the kernels above and below read).
  SampleView<Space> own_block(const SampleView<Space>& s) {
    struct Record {
      std::int64_t gid;
      double x[3], v[3], mass;
      int image_y;
    };
    using Kokkos::HostSpace;
    const auto gid = Kokkos::create_mirror_view_and_copy(HostSpace(), s.p.gid);
    const auto flag = Kokkos::create_mirror_view_and_copy(HostSpace(), s.p.flag);
    const auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), s.p.x);
    const auto v = Kokkos::create_mirror_view_and_copy(HostSpace(), s.p.v);
    const auto m = Kokkos::create_mirror_view_and_copy(HostSpace(), s.p.mass);
    const auto image = Kokkos::create_mirror_view_and_copy(HostSpace(), s.p.image);
    std::vector<Record> mine;
    for (int i = 0; i < s.p.n; ++i)
      if (flag(i) != Frozen) mine.push_back({gid(i), {x(i, 0), x(i, 1), x(i, 2)}, {v(i, 0), v(i, 1), v(i, 2)}, m(i), image(i, 1)});
    const std::vector<Record> got = route_to_blocks(mine, [](const Record& r) { return r.gid; }, starts_, index_.block.ranks);
    if (host_block_.n != int(got.size())) host_block_.resize(int(got.size()));
    for (int k = 0; k < host_block_.n; ++k) {
      const Record& r = got[std::size_t(k)];
      host_block_.gid(k) = r.gid;
      host_block_.flag(k) = Flowing;
      host_block_.mass(k) = r.mass;
      host_block_.image(k, 1) = r.image_y;
      for (int d = 0; d < 3; ++d) { host_block_.x(k, d) = r.x[d]; host_block_.v(k, d) = r.v[d]; }
    }
    deep_copy_particles(block_, host_block_);
    SampleView<Space> out = s;
    out.p = block_;
    return out;
  }

  void signals(const SampleView<Space>& s) {
    // One type per declaration (nvcc insists that every auto in one declaration deduce alike).
    const auto x = s.p.x, v = s.p.v;
    const auto origin = origin_, msd = msd_signal_, vacf = vacf_signal_, flow = flow_;
    const auto image = s.p.image;
    const auto gid = s.p.gid;
    const auto item = index_.of_gid;
    const DepthBins bins = bins_;
    const double ly = s.box.length(1), dts = dt_sample_;
    const bool first = samples_ == 0;
    Kokkos::parallel_for("repose::dynamics_signals", Kokkos::RangePolicy<Space>(0, s.p.n), KOKKOS_LAMBDA(int i) {
      const int k = item(gid(i));
      if (k < 0) return;
      const int b = bins.of(x(i, 2));
      const double dvx = v(i, 0) - flow(b, 1) / flow(b, 0);
      const double y = x(i, 1) + image(i, 1) * ly;
      if (first) { origin(k, 0) = 0.0; origin(k, 1) = y; origin(k, 2) = x(i, 2); }
      msd(k, 0) = origin(k, 0);          // non-affine x displacement up to this sample
      msd(k, 1) = y - origin(k, 1);
      msd(k, 2) = x(i, 2) - origin(k, 2);
      origin(k, 0) += dvx * dts;         // ... and over the interval that starts now
      vacf(k, 0) = dvx; vacf(k, 1) = v(i, 1); vacf(k, 2) = v(i, 2);
    });
  }

 private:
  template <class Values>
  void write_correlator(Hdf5File& out, const std::string& group, const std::vector<long>& lags,
                        const std::vector<double>& origins, Values values) const {
    std::vector<double> t;
    for (long lag : lags) t.push_back(lag * dt_sample_);
    const hsize_t n = t.size();
    out.put(group + "/lag_time", t, {n});
    out.put(group + "/origins", origins, {n});
    for (int d = 0; d < 3; ++d) out.put(group + "/" + std::string(1, "xyz"[d]), values(d), {n});
  }

  int every_;
  double dt_sample_;
  ItemIndex<Space> index_;
  DepthBins bins_;
  DisplacementCorrelator<Space> corr_;
  Kokkos::View<double**, memory_space> origin_;  // (item, [x non-affine so far, y0, z0])
  mutable std::vector<double> whole_origin_;     // under MPI: collect()'s origins of every rank (on rank 0)
  Kokkos::View<double**, memory_space> msd_signal_, vacf_signal_;
  Kokkos::View<double**, memory_space> flow_;    // (bin, [mass, x-momentum])
  std::vector<std::int64_t> starts_;             // every rank's first id (route_to_blocks)
  HostParticles host_block_;                     // under MPI: the routed block, kept from sample to sample
  Particles<Space> block_;
  long samples_ = 0;
};

}  // namespace repose
