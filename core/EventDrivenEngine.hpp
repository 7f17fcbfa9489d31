#pragma once
// The event-driven engine behind the Engine interface (EngineSetup::engine = "event_driven"):
// HardSphereSystem does the dynamics; this class gives the driver, the checkpoints and the
// analysis stage what they get from the soft-sphere engine. It runs on the host, in one thread,
// on one process; its Space is the host space the analysis stage runs on.
//
// Time: the driver still counts steps of EngineSetup::dt, which for hard spheres is only the
// clock of sampling and output (a collision happens when it happens, not on a step).
// Contacts at a sample: the pairs that collided in the last contact_window, with the mean force
// impulse / window (EngineSetup.hpp); walls are not contacts. The energy ledger: kinetic,
// potential and dissipated (normal, and Walton's tangential); no elastic energy.
#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "core/Engine.hpp"
#include "core/HardSphereSystem.hpp"
#include "core/SampleView.hpp"
#include "core/ThermoReduce.hpp"

namespace repose {

inline HardSphereSetup hard_sphere_setup(const EngineSetup& s) {
  HardSphereSetup h;
  h.box = s.box;
  h.periodic_z = s.event_driven.periodic_z;
  h.gravity = s.gravity.vector();
  h.rule = s.event_driven.rule;
  h.walls = s.walls;
  return h;
}

template <class Space>
class EventDrivenEngine final : public Engine, public SampleSource<Space> {
  static_assert(Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Space::memory_space>::accessible,
                "the event-driven engine runs on the host");

 public:
  EventDrivenEngine(const EngineSetup& setup, const HostParticles& p, std::function<void(const std::string&)> w)
      : setup_(setup), system_(hard_sphere_setup(setup), p, setup.start_step * setup.dt), step_(setup.start_step) {
    if (w) warn = std::move(w);
    start(p);
  }

  // Continues from a checkpoint: the same particles, TC times, dissipation shares and grid, so the
  // rebuilt system is the one the interrupted run had (HardSphereSystem::rebuild).
  EventDrivenEngine(const EngineSetup& setup, const EngineState& st, std::function<void(const std::string&)> w)
      : setup_(setup), system_(restored_system(setup, st)) {
    if (w) warn = std::move(w);
    start(st.particles);
    step_ = st.step;
    if (!st.last_collision.empty()) system_.set_last_collisions(st.last_collision);
    std::vector<double> d(2 * p_.n);
    for (int i = 0; i < p_.n && st.dissipated.size() == 3 * std::size_t(p_.n); ++i)
      for (int k = 0; k < 2; ++k) d[2 * i + k] = st.dissipated[3 * i + k];
    system_.set_dissipation(d);
    sync();
  }

  void run(long steps, bool record_contacts = false) override {
    const long target = step_ + steps;
    const double t_end = target * setup_.dt;
    if (record_contacts) {
      const double window = setup_.event_driven.contact_window;
      system_.run_until(std::max(system_.time(), t_end - window));
      records_.clear();
      system_.record(&records_);
      const double t_window = system_.time();
      system_.run_until(t_end);
      system_.record(nullptr);
      contacts_from_records(std::max(t_end - t_window, 1e-300));
    } else {
      system_.run_until(t_end);
    }
    step_ = target;
    sync();
  }

  Thermo thermo() override {
    Thermo t = finish_thermo(thermo_sums(p_, stats_, setup_), step_, setup_.dt);
    t.hard = 1;
    return t;
  }
  HostParticles host_state() const override { return copy(); }
  HostParticles owned_particles() const override { return copy(); }

  EngineState state() const override {
    EngineState s;
    s.particles = copy();
    s.step = step_;
    const int n = p_.n;
    s.dissipated.assign(3 * std::size_t(n), 0.0);
    const auto d = system_.dissipation();
    for (int i = 0; i < n; ++i) {
      s.dissipated[3 * i] = d[2 * i];
      s.dissipated[3 * i + 1] = s.dissipated[3 * i + 2] = d[2 * i + 1];
    }
    s.elastic.assign(2 * std::size_t(n), 0.0);
    s.contacts.assign(3 * std::size_t(n), 0.0);
    s.max_overlap.assign(n, 0.0);
    s.wall_shear.assign(std::size_t(n) * max_walls * 3, 0.0);
    s.last_collision = system_.last_collisions();
    const HardSphereGrid g = system_.grid();
    s.grid = {g.z_lo, double(g.z_cells)};
    return s;
  }

  void set_gravity(const Gravity& g) override {
    setup_.gravity = g;
    system_.set_gravity(g.vector());
  }
  const EngineSetup& setup() const override { return setup_; }
  long step() const override { return step_; }
  int neighbor_builds() const override { return 0; }
  std::string description() const override {
    const HardSphereRule& r = setup_.event_driven.rule;
    std::ostringstream s;
    s << "event-driven hard spheres on the host (one thread), e = " << r.e;
    if (r.v_bizon > 0) s << " (elastic below v = " << r.v_bizon << ", Bizon)";
    if (r.mu > 0) s << ", Walton mu = " << r.mu << ", beta0 = " << r.beta0; else s << ", smooth";
    s << (r.t_c > 0 ? ", TC model t_c = " + std::to_string(r.t_c) : ", no TC model")
      << (setup_.event_driven.periodic_z ? ", periodic in z" : "") << ", contacts: collisions in the last "
      << setup_.event_driven.contact_window << " tau";
    return s.str();
  }

  SampleView<Space> sample_view() override {
    return SampleView<Space>{p_, list_, stats_, setup_.box, setup_.gravity, step_, step_ * setup_.dt};
  }

  const HardSphereSystem& system() const { return system_; }

 private:
  EngineSetup setup_;
  HardSphereSystem system_;
  Particles<Space> p_;  // the state at the last stop, for thermo, output and the analysis stage
  NeighborList<Space> list_;
  ContactStats<Space> stats_;
  std::vector<CollisionRecord> records_;
  std::unordered_map<std::int64_t, int> row_of_gid_;
  long step_ = 0;

  static HardSphereSystem restored_system(const EngineSetup& setup, const EngineState& st) {
    const HardSphereGrid g = st.grid.size() == 2 ? HardSphereGrid{st.grid[0], int(st.grid[1])} : HardSphereGrid{};
    return HardSphereSystem(hard_sphere_setup(setup), st.particles, st.step * setup.dt, 1e-9, &g);
  }

  void start(const HostParticles& p) {
    if (setup_.event_driven.contact_window <= 0) throw std::invalid_argument("event_driven.contact_window must be > 0");
    p_.resize(p.n);
    Kokkos::deep_copy(p_.radius, p.radius);
    Kokkos::deep_copy(p_.mass, p.mass);
    Kokkos::deep_copy(p_.gid, p.gid);
    Kokkos::deep_copy(p_.flag, p.flag);
    for (int i = 0; i < p.n; ++i) row_of_gid_[p.gid(i)] = i;
    stats_.resize(p.n);
    list_.with_history = false;
    contacts_from_records(1.0);  // none yet
    sync();
  }

  HostParticles copy() const {
    HostParticles h(p_.n);
    deep_copy_particles(h, p_);
    return h;
  }

  // p_ and the ledger from the system at its current time.
  void sync() {
    HostParticles h(p_.n);
    Kokkos::deep_copy(h.x, p_.x); Kokkos::deep_copy(h.v, p_.v); Kokkos::deep_copy(h.omega, p_.omega);
    Kokkos::deep_copy(h.image, p_.image);
    system_.copy_to(h);
    Kokkos::deep_copy(p_.x, h.x); Kokkos::deep_copy(p_.v, h.v); Kokkos::deep_copy(p_.omega, h.omega);
    Kokkos::deep_copy(p_.image, h.image);
    Kokkos::deep_copy(p_.x_build, h.x);
    const auto d = system_.dissipation();
    for (int i = 0; i < p_.n; ++i) {
      stats_.dissipated(i, 0) = d[2 * i];
      stats_.dissipated(i, 1) = stats_.dissipated(i, 2) = d[2 * i + 1];  // all tangential loss is Walton's
    }
  }

  // The window's collisions as contact rows: each pair once, on the row of its lower gid (or of
  // its flowing sphere when the partner is frozen), with the mean force on that row's sphere.
  void contacts_from_records(double window) {
    struct Pair { int owner, partner; Vec3 impulse; bool sliding; };
    std::map<std::pair<std::int64_t, std::int64_t>, Pair> pairs;
    for (const CollisionRecord& r : records_) {
      if (r.b < 0) continue;  // a wall
      const int a = row_of_gid_.at(r.a), b = row_of_gid_.at(r.b);
      const bool a_owns = p_.flag(b) == Frozen || (p_.flag(a) != Frozen && r.a < r.b);
      const auto key = std::make_pair(std::min(r.a, r.b), std::max(r.a, r.b));
      auto it = pairs.emplace(key, Pair{a_owns ? a : b, a_owns ? b : a, Vec3{0, 0, 0}, false}).first;
      it->second.impulse += (a_owns ? 1.0 : -1.0) * r.impulse;
      it->second.sliding = it->second.sliding || r.sliding;
    }
    const int n = p_.n;
    std::vector<int> rows(n, 0);
    for (const auto& kv : pairs) ++rows[kv.second.owner];
    int width = 1;
    for (int r : rows) width = std::max(width, r);
    list_.neigh = typename NeighborList<Space>::template View<int**>("neigh", n, width);
    list_.count = typename NeighborList<Space>::template View<int*>("count", n);
    stats_.pair_force = typename ContactStats<Space>::template View<double** [5]>("pair_force", n, width);
    Kokkos::deep_copy(stats_.contacts, 0);
    for (const auto& kv : pairs) {
      const Pair& c = kv.second;
      const int k = list_.count(c.owner)++;
      list_.neigh(c.owner, k) = c.partner;
      Vec3 del{p_.x(c.owner, 0) - p_.x(c.partner, 0), p_.x(c.owner, 1) - p_.x(c.partner, 1),
               p_.x(c.owner, 2) - p_.x(c.partner, 2)};
      setup_.box.minimum_image(del);
      if (setup_.event_driven.periodic_z) del.z -= setup_.box.length(2) * std::round(del.z / setup_.box.length(2));
      const Vec3 f = (1.0 / window) * c.impulse;
      stats_.pair_force(c.owner, k, 0) = f.x;
      stats_.pair_force(c.owner, k, 1) = f.y;
      stats_.pair_force(c.owner, k, 2) = f.z;
      stats_.pair_force(c.owner, k, 3) = dot(f, del) / std::sqrt(norm2(del));
      stats_.pair_force(c.owner, k, 4) = 1.0;
      const bool frozen_partner = p_.flag(c.partner) == Frozen;
      for (int end : {c.owner, c.partner}) {
        if (p_.flag(end) == Frozen) continue;
        ++stats_.contacts(end, frozen_partner ? 1 : 0);
        if (c.sliding) ++stats_.contacts(end, 2);
      }
    }
  }
};

}  // namespace repose
