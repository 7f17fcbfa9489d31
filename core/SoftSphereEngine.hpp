#pragma once
// The soft-sphere DEM engine: velocity Verlet around the generic contact kernel, with a Verlet
// list rebuilt when any particle has moved more than half the skin, and the numerical guards.
// With a Domain (EngineSetup::parallel) it runs one rank's subdomain: ghosts refreshed every step,
// migration at each rebuild, global rebuild decisions and reductions; the trajectory is bitwise
// the one-process trajectory (tests/mpi/test_decomposition.cpp).
#include <Kokkos_Core.hpp>
#include <cmath>
#include <sstream>
#include <optional>
#include <unordered_map>

#include "core/ContactLoop.hpp"
#include "core/ViewIO.hpp"
#include "core/Engine.hpp"
#include "core/NumericalError.hpp"
#include "core/PeriodicWrap.hpp"
#include "core/SampleView.hpp"
#include "core/SpatialSort.hpp"
#include "core/ThermoReduce.hpp"
#include "core/StabilityGuard.hpp"
#include "core/VelocityVerlet.hpp"
#include "parallel/Domain.hpp"
#include "parallel/GatherSample.hpp"
#include "parallel/GatherState.hpp"

namespace repose {

template <class Space, class Law, bool HasWalls>
class SoftSphereEngine final : public Engine, public SampleSource<Space> {
 public:
  SoftSphereEngine(const EngineSetup& setup, const HostParticles& host, std::function<void(const std::string&)> w)
      : setup_(setup), step_(setup.start_step) {
    start(host, w);
    if (domain_) {
      wrap_periodic(p_, setup_.box);
      keep_owned(p_, stats_, p_.x, domain_->decomposition());
    }
    rebuild();
    compute_forces(false);
  }

  // Continues from a checkpoint: the saved positions (unwrapped since the last build, as they
  // were), forces, springs and counters. The list is rebuilt at the positions of the last build
  // (x_build), so it is the list the interrupted run had, and every later rebuild happens at the
  // same step as without the stop; on any rank count (ownership is decided at x_build too).
  SoftSphereEngine(const EngineSetup& setup, const EngineState& state, std::function<void(const std::string&)> w)
      : setup_(setup) {
    start(state.particles, w);
    from_vector(stats_.dissipated, state.dissipated, "checkpoint: dissipated");
    from_vector(stats_.elastic, state.elastic, "checkpoint: elastic");
    from_vector(stats_.contacts, state.contacts, "checkpoint: contacts");
    from_vector(stats_.max_overlap, state.max_overlap, "checkpoint: max_overlap");
    from_vector(stats_.wall_shear, state.wall_shear, "checkpoint: wall_shear");
    if (domain_) keep_owned(p_, stats_, p_.x_build, domain_->decomposition());
    Kokkos::View<double* [3], Kokkos::LayoutRight, typename Space::memory_space> now("x_now", p_.n);
    Kokkos::deep_copy(now, first_rows(p_.x, p_.n));
    Kokkos::deep_copy(p_.x, p_.x_build);
    build_list();
    Kokkos::deep_copy(first_rows(p_.x, p_.n), now);
    if (domain_) domain_->update_ghosts(p_);
    list_.builds = state.builds;
    if (Law::has_history) restore_history(state);
    step_ = state.step;
    if (!state.forces_current) compute_forces(false);
  }

  EngineState state() const override {
    EngineState s;
    s.particles = owned_particles();
    s.step = step_;
    s.builds = list_.builds;
    s.dissipated = to_vector(stats_.dissipated);
    s.elastic = to_vector(stats_.elastic);
    s.contacts = to_vector(stats_.contacts);
    s.max_overlap = to_vector(stats_.max_overlap);
    s.wall_shear = to_vector(stats_.wall_shear);
    if (Law::has_history) {
      const auto count = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list_.count);
      const auto partner = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list_.partner);
      const auto shear = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list_.shear);
      for (int i = 0; i < p_.n; ++i)
        for (int k = 0; k < count(i); ++k) {
          if (shear(i, k, 0) == 0 && shear(i, k, 1) == 0 && shear(i, k, 2) == 0) continue;
          s.history_pairs.push_back(s.particles.gid(i));
          s.history_pairs.push_back(partner(i, k));
          for (int d = 0; d < 3; ++d) s.history_shear.push_back(shear(i, k, d));
        }
    }
    return domain_ ? gather_state(s, domain_->decomposition().comm) : s;
  }

  void run(long steps, bool record_contacts = false) override {
    for (long s = 0; s < steps; ++s) {
      const bool record = record_contacts && s == steps - 1;
      // Made afresh for each half: a migration replaces the particle Views in between.
      using Integrator = VelocityVerlet<Space, Law::needs_rotation>;
      Integrator{p_, setup_.dt}.initial();
      double d2 = max_displacement2(p_);
      if (domain_) d2 = domain_->max(d2);  // the rebuild decision is global
      ++step_;
      if (!(d2 < 1e300)) report_nonfinite(p_, step_);
      if (d2 > 0.25 * setup_.skin * setup_.skin) rebuild();
      else if (domain_) domain_->update_ghosts(p_);
      compute_forces(true, record);
      Integrator{p_, setup_.dt}.final();
      if (step_ % setup_.check_every == 0) check_overlaps();
    }
  }

  Thermo thermo() override {
    ThermoSums t = thermo_sums(p_, stats_, setup_);
    if (domain_) {
      domain_->sum(t.sum, ThermoSums::count);
      t.max_overlap = domain_->max(t.max_overlap);
    }
    Thermo th = finish_thermo(t, step_, setup_.dt);
    if (!setup_.energy_ledger) th.diss_normal = th.diss_tangential = th.diss_sliding = std::nan("");  // not booked
    return th;
  }
  HostParticles host_state() const override {
    return domain_ ? gather_particles(owned_particles(), domain_->decomposition().comm) : owned_particles();
  }
  HostParticles owned_particles() const override {
    HostParticles h(p_.n);
    deep_copy_particles(h, p_);
    return h;
  }
  void set_gravity(const Gravity& g) override { setup_.gravity = g; }
  const EngineSetup& setup() const override { return setup_; }
  long step() const override { return step_; }
  int neighbor_builds() const override { return list_.builds; }
  std::string description() const override {
    std::ostringstream s;
    s << "soft-sphere DEM on " << Space::name() << ", normal " << Law::normal_model::name << ", tangential "
      << Law::tangential_model::name << (Law::has_rolling ? ", rolling resistance" : "")
      << (HasWalls ? ", with walls" : ", no walls");
    if (domain_) s << ", " << domain_->decomposition().describe();
    return s.str();
  }

  // Under MPI: the whole scene gathered on every rank (parallel/GatherSample.hpp).
  SampleView<Space> sample_view() override {
    const SampleView<Space> local = own_view();
    return domain_ ? gather_(local, domain_->decomposition().comm) : local;
  }
  SampleView<Space> local_view() override {
    SampleView<Space> v = own_view();
    if (domain_) {
      v.whole = false;
      v.ranks.comm = domain_->decomposition().comm;
      MPI_Comm_rank(v.ranks.comm, &v.ranks.rank);
      MPI_Comm_size(v.ranks.comm, &v.ranks.size);
    }
    return v;
  }

  // Seconds spent in halo exchange and migration (0 without a domain decomposition).
  double communication_seconds() const { return domain_ ? domain_->comm_seconds() : 0.0; }
  // The rank grid; null without a domain decomposition.
  const Decomposition* decomposition() const { return domain_ ? &domain_->decomposition() : nullptr; }

  // Direct access for the tests.
  Particles<Space>& particles() { return p_; }
  NeighborList<Space>& neighbor_list() { return list_; }
  ContactStats<Space>& stats() { return stats_; }

 private:
  // The whole scene on the device, its walls, the time-step check, and the domain when the setup
  // asks for a decomposition (sized by the largest radius of the whole scene).
  void start(const HostParticles& host, std::function<void(const std::string&)> w) {
    if (w) warn = std::move(w);
    if (int(setup_.walls.size()) > max_walls) throw std::runtime_error("at most 4 walls are supported");
    deep_copy_particles(p_, host);
    list_.skin = setup_.skin;
    list_.with_history = Law::has_history;
    stats_.resize(p_.n);
    walls_.count = int(setup_.walls.size());
    for (int k = 0; k < walls_.count; ++k) walls_.wall[k] = setup_.walls[k];
    check_time_step(setup_, host, warn);
    if (setup_.parallel.comm != MPI_COMM_NULL) {
      const auto dd = Decomposition::create(setup_.parallel.comm, setup_.box, setup_.parallel.grid);
      domain_.emplace(dd, NeighborList<Space>::max_radius(p_), setup_.skin);
    }
  }

  void restore_history(const EngineState& state) {
    std::unordered_map<std::uint64_t, std::size_t> spring;
    const auto key = [](std::int64_t a, std::int64_t b) { return std::uint64_t(a) << 32 | std::uint64_t(b); };
    const auto gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.gid);
    std::unordered_map<std::int64_t, int> owned;  // the rows this process holds
    for (int i = 0; i < p_.n; ++i) owned[gid(i)] = i;
    for (std::size_t e = 0; 2 * e < state.history_pairs.size(); ++e)
      if (owned.count(state.history_pairs[2 * e])) spring[key(state.history_pairs[2 * e], state.history_pairs[2 * e + 1])] = e;
    const auto count = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list_.count);
    const auto partner = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list_.partner);
    auto shear = Kokkos::create_mirror_view(list_.shear);
    Kokkos::deep_copy(shear, 0.0);
    std::size_t found = 0;
    for (int i = 0; i < p_.n; ++i)
      for (int k = 0; k < count(i); ++k) {
        const auto it = spring.find(key(gid(i), partner(i, k)));
        if (it == spring.end()) continue;
        for (int d = 0; d < 3; ++d) shear(i, k, d) = state.history_shear[3 * it->second + d];
        ++found;
      }
    if (found != spring.size())
      throw std::runtime_error("checkpoint: " + std::to_string(spring.size() - found) +
                               " tangential springs belong to pairs that are not neighbours (inconsistent checkpoint)");
    Kokkos::deep_copy(list_.shear, shear);
  }

  void rebuild() {
    wrap_periodic(p_, setup_.box);
    if (domain_) domain_->migrate_particles(p_, stats_, list_);
    if (setup_.sort_every > 0 && list_.builds % setup_.sort_every == 0) sort_spatially(p_, stats_, list_, setup_.box);
    build_list();
  }
  void build_list() {
    if (domain_) domain_->build_list(p_, list_, setup_.box);
    else list_.build(p_, setup_.box);
  }
  void compute_forces(bool advance = true, bool record = false) {
    if (record && (stats_.pair_force.extent(0) != list_.neigh.extent(0) || stats_.pair_force.extent(1) != list_.neigh.extent(1)))
      stats_.pair_force = decltype(stats_.pair_force)("pair_force", list_.neigh.extent(0), list_.neigh.extent(1));
    if (setup_.energy_ledger) run_kernel<true>(advance, record);
    else run_kernel<false>(advance, record);
  }
  template <bool Ledger>
  void run_kernel(bool advance, bool record) {
    ContactKernel<Space, Law, HasWalls, Ledger>{p_, list_, stats_, setup_.params, walls_, setup_.box, setup_.gravity.vector(),
                                                setup_.dt, setup_.viscous_drag, advance, record}.run();
  }
  void check_overlaps() {
    WorstOverlap w = worst_overlap(p_, stats_);
    if (domain_) w = domain_->worst(w);
    judge_overlap(w, step_, warn, warned_overlap_);
  }

  SampleView<Space> own_view() const {
    return SampleView<Space>{p_, list_, stats_, setup_.box, setup_.gravity, step_, step_ * setup_.dt};
  }

  EngineSetup setup_;
  Particles<Space> p_;
  NeighborList<Space> list_;
  ContactStats<Space> stats_;
  WallSet walls_;
  std::optional<Domain<Space>> domain_;
  SampleGather<Space> gather_;  // under MPI: the analysis stage's samples, buffers kept
  long step_ = 0;
  bool warned_overlap_ = false;
};

}  // namespace repose
