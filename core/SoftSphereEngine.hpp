#pragma once
// The soft-sphere DEM engine: velocity Verlet around the generic contact kernel, with a Verlet
// list rebuilt when any particle has moved more than half the skin, and the numerical guards.
#include <Kokkos_Core.hpp>
#include <cmath>
#include <sstream>

#include "core/ContactLoop.hpp"
#include "core/Engine.hpp"
#include "core/NumericalError.hpp"
#include "core/PeriodicWrap.hpp"
#include "core/SampleView.hpp"
#include "core/SpatialSort.hpp"
#include "core/ThermoReduce.hpp"
#include "core/StabilityGuard.hpp"
#include "core/VelocityVerlet.hpp"

namespace repose {

template <class Space, class Law, bool HasWalls>
class SoftSphereEngine final : public Engine, public SampleSource<Space> {
 public:
  SoftSphereEngine(const EngineSetup& setup, const HostParticles& host, std::function<void(const std::string&)> w)
      : setup_(setup) {
    if (w) warn = std::move(w);
    if (int(setup.walls.size()) > max_walls) throw std::runtime_error("at most 4 walls are supported");
    deep_copy_particles(p_, host);
    list_.skin = setup.skin;
    list_.with_history = Law::has_history;
    stats_.resize(p_.n);
    walls_.count = int(setup.walls.size());
    for (int w = 0; w < walls_.count; ++w) walls_.wall[w] = setup.walls[w];
    check_time_step(setup, host, warn);
    rebuild();
    compute_forces(false);
  }

  void run(long steps, bool record_contacts = false) override {
    VelocityVerlet<Space, Law::needs_rotation> vv{p_, setup_.dt};
    for (long s = 0; s < steps; ++s) {
      const bool record = record_contacts && s == steps - 1;
      vv.initial();
      const double d2 = max_displacement2(p_);
      ++step_;
      if (!(d2 < 1e300)) report_nonfinite(p_, step_);
      if (d2 > 0.25 * setup_.skin * setup_.skin) rebuild();
      compute_forces(true, record);
      vv.final();
      if (step_ % setup_.check_every == 0) check_overlaps(p_, stats_, step_, warn, warned_overlap_);
    }
  }

  Thermo thermo() override { return measure_thermo(p_, stats_, setup_, step_); }
  HostParticles host_state() const override {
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
      << Law::tangential_model::name << (HasWalls ? ", with walls" : ", no walls");
    return s.str();
  }

  SampleView<Space> sample_view() override {
    return {p_, list_, stats_, setup_.box, setup_.gravity, step_, step_ * setup_.dt};
  }

  // Direct access for the tests.
  Particles<Space>& particles() { return p_; }
  NeighborList<Space>& neighbor_list() { return list_; }
  ContactStats<Space>& stats() { return stats_; }

 private:
  void rebuild() {
    wrap_periodic(p_, setup_.box);
    if (setup_.sort_every > 0 && list_.builds % setup_.sort_every == 0) sort_spatially(p_, stats_, list_, setup_.box);
    list_.build(p_, setup_.box);
  }
  void compute_forces(bool advance = true, bool record = false) {
    if (record && (stats_.pair_force.extent(0) != list_.neigh.extent(0) || stats_.pair_force.extent(1) != list_.neigh.extent(1)))
      stats_.pair_force = decltype(stats_.pair_force)("pair_force", list_.neigh.extent(0), list_.neigh.extent(1));
    ContactKernel<Space, Law, HasWalls>{p_,    list_, stats_, setup_.params, walls_, setup_.box, setup_.gravity.vector(),
                                        setup_.dt, setup_.viscous_drag, advance, record}.run();
  }

  EngineSetup setup_;
  Particles<Space> p_;
  NeighborList<Space> list_;
  ContactStats<Space> stats_;
  WallSet walls_;
  long step_ = 0;
  bool warned_overlap_ = false;
};

}  // namespace repose
