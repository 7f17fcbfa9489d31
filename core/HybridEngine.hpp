#pragma once
// The event-driven/soft-sphere hybrid (EngineSetup::engine = "hybrid"): one engine at a time, the
// soft-sphere DEM where contacts endure and the event-driven engine where the flow is
// collisional, switched by the regime monitor of HybridSetup (EngineSetup.hpp) at check
// boundaries. The switch converts the state:
// - soft to hard: overlaps removed (core/OverlapRemoval.hpp: momenta and kinetic energy exactly
//   kept), tangential springs and the elastic energy of the overlaps dropped;
// - hard to soft: the positions as they are (no overlaps), tangential springs start at zero;
// - an inelastic collapse in the hard phase: the interval is redone by the soft engine from its
//   start, and the soft phase must then last twice as many checks below z_to_hard as after the
//   previous collapse (hold x 2^collapses) before it may switch back: no flapping.
// The energy ledger stays closed: what an engine dissipated, and what a conversion removed (the
// elastic energy, and m g . dx of the separation), is carried as dissipation (normal). Every
// switch is logged with its reason and those numbers.
#include <cmath>
#include <memory>
#include <sstream>

#include "core/Engine.hpp"
#include "core/EventDrivenEngine.hpp"
#include "core/NumericalError.hpp"
#include "core/OverlapRemoval.hpp"
#include "core/StabilityGuard.hpp"

namespace repose {

template <class Space>
class HybridEngine final : public Engine, public SampleSource<Space> {
 public:
  HybridEngine(const EngineSetup& setup, const HostParticles& p, std::function<void(const std::string&)> w)
      : setup_(setup) {
    if (w) warn = std::move(w);
    tc_soft_ = shortest_contact_time(phase_setup(false), p);
    if (setup.hybrid.start == "event_driven") {
      HostParticles q = copy_of(p);
      convert_to_hard(q, "the run starts event-driven (hybrid.start)", 0.0);
      switches_ = 0;
    } else {
      hard_ = false;
      inner_ = make_engine<Space>(phase_setup(false), p, warn);
      warn("hybrid, step " + std::to_string(setup.start_step) + ": starts with the soft-sphere DEM (hybrid.start)");
    }
  }

  // Continues from a checkpoint: the phase, the carried dissipation and the monitor's state, and
  // the phase's engine restored from the same state.
  HybridEngine(const EngineSetup& setup, const EngineState& st, std::function<void(const std::string&)> w)
      : setup_(setup) {
    if (w) warn = std::move(w);
    if (st.hybrid.size() != 8) throw std::runtime_error("checkpoint: the hybrid engine's state is missing or malformed");
    hard_ = st.hybrid[0] != 0;
    for (int k = 0; k < 3; ++k) carried_[k] = st.hybrid[1 + k];
    below_ = int(st.hybrid[4]);
    collisions_base_ = -long(st.hybrid[5]);
    tc_soft_ = st.hybrid[6];
    collapses_ = int(st.hybrid[7]);
    inner_ = restore_engine<Space>(phase_setup(hard_), st, warn);
  }

  void run(long steps, bool record_contacts = false) override {
    const long every = setup_.hybrid.check_every;
    long left = steps;
    while (left > 0) {
      if (step() > setup_.start_step && step() % every == 0 && step() != last_check_) monitor();
      const long piece = std::min(left, every - step() % every);
      run_piece(piece, record_contacts && piece == left);
      left -= piece;
    }
  }

  Thermo thermo() override {
    Thermo t = inner_->thermo();
    t.diss_normal += carried_[0];
    t.diss_tangential += carried_[1];
    t.diss_sliding += carried_[2];
    return t;
  }
  HostParticles host_state() const override { return inner_->host_state(); }
  HostParticles owned_particles() const override { return inner_->owned_particles(); }
  EngineState state() const override {
    EngineState s = inner_->state();
    s.hybrid = {hard_ ? 1.0 : 0.0, carried_[0], carried_[1], carried_[2], double(below_),
                double(hard_ ? collisions() - collisions_base_ : 0), tc_soft_, double(collapses_)};
    return s;
  }
  void set_gravity(const Gravity& g) override {
    setup_.gravity = g;
    inner_->set_gravity(g);
  }
  const EngineSetup& setup() const override { return setup_; }
  long step() const override { return inner_->step(); }
  int neighbor_builds() const override { return inner_->neighbor_builds(); }
  std::string description() const override {
    std::ostringstream s;
    const HybridSetup& h = setup_.hybrid;
    s << "hybrid (soft to hard below z = " << h.z_to_hard << " for " << h.hold << " checks, hard to soft above z = "
      << h.z_to_soft << " or on inelastic collapse; checks every " << h.check_every << " steps), now: " << inner_->description();
    return s.str();
  }
  SampleView<Space> sample_view() override { return dynamic_cast<SampleSource<Space>&>(*inner_).sample_view(); }
  SampleView<Space> local_view() override { return dynamic_cast<SampleSource<Space>&>(*inner_).local_view(); }

  bool hard() const { return hard_; }
  int switches() const { return switches_; }

 private:
  EngineSetup setup_;
  std::unique_ptr<Engine> inner_;
  bool hard_ = false;
  double carried_[3] = {0, 0, 0};  // dissipation of earlier phases and conversions: normal, tangential, sliding
  double tc_soft_ = 0;
  int below_ = 0;                  // consecutive checks below z_to_hard
  long collisions_base_ = 0;       // the event-driven engine's collision count at the last check
  long last_check_ = -1;
  int switches_ = 0;
  int collapses_ = 0;

  EngineSetup phase_setup(bool hard) const {
    EngineSetup s = setup_;
    s.engine = hard ? "event_driven" : "soft";
    s.start_step = inner_ ? inner_->step() : setup_.start_step;
    return s;
  }

  static HostParticles copy_of(const HostParticles& p) {
    HostParticles q(p.n);
    deep_copy_particles(q, p);
    return q;
  }

  long collisions() const {
    return static_cast<const EventDrivenEngine<Space>&>(*inner_).system().counters().collisions();
  }

  void run_piece(long piece, bool record) {
    if (!hard_) { inner_->run(piece, record); return; }
    const EngineState before = inner_->state();
    try {
      inner_->run(piece, record);
    } catch (const NumericalError& e) {
      // Collapse: redo the interval with soft spheres from its start.
      inner_ = restore_engine<Space>(phase_setup(true), before, warn);
      ++collapses_;
      convert_to_soft(std::string("inelastic collapse in the event-driven engine (") + e.what() + ")");
      inner_->run(piece, record);
    }
  }

  // The expected coordination of the last interval and the switch it calls for.
  void monitor() {
    last_check_ = step();
    const HybridSetup& h = setup_.hybrid;
    const Thermo t = inner_->thermo();
    if (!hard_) {
      below_ = t.z_all < h.z_to_hard ? below_ + 1 : 0;
      const long needed = long(h.hold) << std::min(collapses_, 20);
      if (below_ >= needed) {
        std::ostringstream why;
        why << "z = " << t.z_all << " below hybrid.z_to_hard = " << h.z_to_hard << " for " << below_ << " checks";
        HostParticles p = inner_->host_state();
        convert_to_hard(p, why.str(), t.elastic);
      }
      return;
    }
    const long now = collisions();
    const double interval = h.check_every * setup_.dt;
    const double rate = t.n_flowing > 0 ? 2.0 * double(now - collisions_base_) / (t.n_flowing * interval) : 0.0;
    collisions_base_ = now;
    const double z = rate * tc_soft_;
    if (z > h.z_to_soft) {
      std::ostringstream why;
      why << "collision rate " << rate << " per sphere x soft contact time " << tc_soft_ << " = " << z
          << " above hybrid.z_to_soft = " << h.z_to_soft;
      convert_to_soft(why.str());
    }
  }

  void carry_dissipation(const Thermo& t) {
    carried_[0] += t.diss_normal;
    carried_[1] += t.diss_tangential;
    carried_[2] += t.diss_sliding;
  }

  // p: the state to continue from (overlaps are removed here); elastic: the soft engine's elastic
  // energy, which the conversion drops.
  void convert_to_hard(HostParticles& p, const std::string& why, double elastic) {
    const double pe_before = potential(p);
    if (inner_) carry_dissipation(inner_->thermo());
    const OverlapRemovalReport r = remove_overlaps(p, setup_.box, setup_.event_driven.periodic_z, setup_.walls);
    const double removed = elastic + pe_before - potential(p);
    carried_[0] += removed;
    EngineState st;
    st.particles = p;
    st.step = inner_ ? inner_->step() : setup_.start_step;
    inner_ = restore_engine<Space>(phase_setup(true), st, warn);
    hard_ = true;
    below_ = 0;
    collisions_base_ = collisions();
    std::ostringstream m;
    m << "soft to hard: " << why << "; " << r.pairs << " overlaps removed in " << r.sweeps << " sweeps (largest "
      << r.max_overlap << " d, largest displacement " << r.max_displacement << " d), elastic + potential energy "
      << removed << " carried as dissipation; momenta and kinetic energy unchanged";
    log_switch(m.str());
  }

  void convert_to_soft(const std::string& why) {
    const Thermo t = inner_->thermo();
    carry_dissipation(t);
    const HostParticles p = inner_->host_state();
    inner_ = make_engine<Space>(phase_setup(false), p, warn);
    hard_ = false;
    below_ = 0;
    log_switch("hard to soft: " + why + "; positions and velocities as they were, tangential springs start at zero");
  }

  double potential(const HostParticles& p) const {
    const Vec3 g = setup_.gravity.vector();
    double e = 0;
    for (int i = 0; i < p.n; ++i)
      if (p.flag(i) != Frozen)
        e -= p.mass(i) * (g.x * (p.x(i, 0) + p.image(i, 0) * setup_.box.length(0)) +
                          g.y * (p.x(i, 1) + p.image(i, 1) * setup_.box.length(1)) + g.z * p.x(i, 2));
    return e;
  }

  void log_switch(const std::string& what) {
    ++switches_;
    std::ostringstream m;
    m << "hybrid, step " << (inner_ ? inner_->step() : setup_.start_step) << ": " << what;
    warn(m.str());
  }
};

}  // namespace repose
