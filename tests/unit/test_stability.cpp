// Numerical trouble is caught: a time step too large for the contact time, NaN, runaway overlaps;
// and hard cases stay well behaved: a 100x stiffer contact with its matching step, a high-speed
// impact, a 1:5 polydisperse packing, and a pile at rest below the angle of repose.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <random>
#include <string>

#include "Backends.hpp"
#include "SceneHelpers.hpp"
#include "core/NumericalError.hpp"
#include "physics/Restitution.hpp"

namespace repose::test {

template <class Space>
class Stability : public ::testing::Test {};
TYPED_TEST_SUITE(Stability, Backends, BackendName);

template <class F>
std::string error_of(F&& f) {
  try { f(); } catch (const NumericalError& e) { return e.what(); }
  return "";
}

TYPED_TEST(Stability, TimeStepAboveTenthOfContactTimeIsRefused) {
  EngineSetup s = free_space();
  s.dt = 1e-3;  // t_c = 5e-3
  std::vector<std::string> warnings;
  const std::string msg = error_of([&] { make_engine<TypeParam>(s, make_particles({Ball{{5, 5, 5}}})); });
  EXPECT_NE(msg.find("t_c/10"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Cure"), std::string::npos) << msg;
  s.dt = 3e-4;  // between t_c/25 and t_c/10: a warning naming the numbers
  make_engine<TypeParam>(s, make_particles({Ball{{5, 5, 5}}}), [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("t_c/25"), std::string::npos) << warnings[0];
}

TYPED_TEST(Stability, NaNStopsTheRunNamingTheParticle) {
  EngineSetup s = free_space();
  HostParticles p = make_particles({Ball{{5, 5, 5}}, Ball{{8, 8, 8}}});
  p.gid(1) = 4242;
  p.v(1, 0) = NAN;
  auto engine = make_engine<TypeParam>(s, p);
  const std::string msg = error_of([&] { engine->run(10); });
  EXPECT_NE(msg.find("particle 4242"), std::string::npos) << msg;
  EXPECT_NE(msg.find("step 1"), std::string::npos) << msg;
}

TYPED_TEST(Stability, RunawayOverlapStopsTheRun) {
  EngineSetup s = free_space();
  s.params.kn = 200.0;  // far too soft for a 10 d/tau impact
  s.params.gamma_n = 5.0;
  s.dt = 1e-3;
  s.check_every = 1;
  HostParticles p = make_particles({Ball{{5, 5, 5}, {5, 0, 0}}, Ball{{6.05, 5, 5}, {-5, 0, 0}}});
  std::vector<std::string> warnings;
  auto engine = make_engine<TypeParam>(s, p, [&](const std::string& w) { warnings.push_back(w); });
  const std::string msg = error_of([&] { engine->run(500); });
  EXPECT_NE(msg.find("limit 20%"), std::string::npos) << msg << " / " << engine->thermo().max_overlap;
  EXPECT_FALSE(warnings.empty());  // it passed 5% first
}

// 100x stiffer contacts with dt scaled by 1/10 (t_c/dt unchanged): the same restitution.
TYPED_TEST(Stability, StiffContactWithMatchingStep) {
  for (double factor : {1.0, 100.0}) {
    EngineSetup s = free_space();
    s.friction = false;
    s.params.kn *= factor;
    s.params.gamma_n *= std::sqrt(factor);  // keeps e
    s.dt /= std::sqrt(factor);
    HostParticles p = make_particles({Ball{{5, 5, 5}, {0.5, 0, 0}}, Ball{{6.0 + 0.013, 5, 5}, {-0.5, 0, 0}}});
    auto engine = make_engine<TypeParam>(s, p);
    engine->run(long(0.05 / s.dt));
    const HostParticles r = engine->host_state();
    const double e = hooke_restitution(s.params.kn, s.params.gamma_n, 0.5);
    EXPECT_NEAR((r.v(1, 0) - r.v(0, 0)) / e, 1.0, 4e-3) << "stiffness x" << factor;
  }
}

// A 20 d/tau impact (the overlap reaches ~3% of d at k_n = 2e5) with dt = t_c/50: restitution exact
// to the same 0.4% as at low speed (Hooke's e does not depend on speed), no warning.
TYPED_TEST(Stability, HighSpeedImpact) {
  EngineSetup s = free_space();
  s.friction = false;
  std::vector<std::string> warnings;
  HostParticles p = make_particles({Ball{{5, 5, 5}, {10, 0, 0}}, Ball{{6.01, 5, 5}, {-10, 0, 0}}});
  auto engine = make_engine<TypeParam>(s, p, [&](const std::string& w) { warnings.push_back(w); });
  engine->run(200);
  const HostParticles r = engine->host_state();
  EXPECT_NEAR((r.v(1, 0) - r.v(0, 0)) / 20.0 / hooke_restitution(s.params.kn, s.params.gamma_n, 0.5), 1.0, 4e-3);
  EXPECT_TRUE(warnings.empty());
}

// A 1:5 polydisperse packing (radii 0.1 to 0.5, three layers) dropped onto a floor and spreading:
// no guard fires, overlaps stay small, and the energy ledger closes.
TYPED_TEST(Stability, PolydispersePacking) {
  EngineSetup s = free_space(6, 6);
  s.gravity = {1.0, 0.0};
  s.params.kn = 2.0e4;        // softer than the paper's, so that the smallest pair's t_c allows dt ~ 3e-5
  s.params.kt = 2.0 / 7.0 * s.params.kn;
  s.params.gamma_n = 150.0;   // with a fixed gamma_n the small pairs are nearly elastic otherwise
  PlaneWall floor; floor.params = s.params;
  s.walls = {floor};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Ball> balls;
  for (int k = 0; k < 3; ++k) for (int i = 0; i < 6; ++i) for (int j = 0; j < 6; ++j) {
    Ball b{{0.5 + i + 0.02 * u(rng), 0.5 + j + 0.02 * u(rng), 0.5 + 1.0 * k}};
    b.radius = 0.1 + 0.4 * u(rng);
    balls.push_back(b);
  }
  s.dt = pi / 30.0 / std::sqrt(s.params.kn / (0.5 * sphere_mass(0.1, 6 / pi)));  // t_c/30 of the smallest pair
  std::vector<std::string> warnings;
  auto engine = make_engine<TypeParam>(s, make_particles(balls), [&](const std::string& w) { warnings.push_back(w); });
  const double e0 = engine->thermo().total();
  engine->run(long(3.0 / s.dt));
  const Thermo t = engine->thermo();
  const double dissipated = t.diss_normal + t.diss_tangential + t.diss_sliding;
  EXPECT_GT(dissipated, 1.0);
  EXPECT_LT(std::fabs(t.total() - e0) / dissipated, 1e-3);
  EXPECT_LT(t.max_overlap, 0.05);
  EXPECT_TRUE(warnings.empty());
}

// A pile at rest on the rough base at 12 degrees, well below the angle of repose (about 20 degrees
// for the paper's model): the paper's chute scene, small (8 x 5, 300 flowing), on a base band two
// layers deep (a one-layer base has holes where a sphere can sink to the backstop and rattle),
// flowing for 5 tau at 24 degrees and then stopped at 12 degrees with a drag (1 / tau): a pile
// that stopped after flowing, as in the paper's protocol. (Poured straight at 15 degrees, the
// pile is marginal: 2 of 8 realizations set off once the drag was removed; docs/physics.md.)
// Once per program; never destroyed (its views must not outlive Kokkos).
const EngineState& pile_at_rest(EngineSetup& s) {
  static const Scene* scene = new Scene([] {
    ChuteSpec spec;
    spec.lx = 8; spec.ly = 5; spec.n_flowing = 300; spec.seed = 11;
    spec.base_band = 4.0;
    return build_chute(spec);
  }());
  s.box = scene->box;
  s.walls = scene->walls(s.params);
  s.gravity = {1.0, 12.0};
  static const EngineState* still = new EngineState([&] {
    using Host = Kokkos::DefaultHostExecutionSpace;
    EngineSetup flow = s;
    flow.gravity = {1.0, 24.0};
    auto flowing = make_engine<Host>(flow, scene->particles);
    flowing->run(50000);
    EngineSetup settle = s;
    settle.viscous_drag = 1.0;
    auto engine = restore_engine<Host>(settle, flowing->state());
    for (long steps = 0; steps < 300000; steps += 10000) {
      engine->run(10000);
      const Thermo t = engine->thermo();
      if ((t.ke_trans + t.ke_rot) / t.n_flowing < 1e-12) break;
    }
    return engine->state();  // with its springs: without them the pile would give way
  }());
  return *still;
}

struct Stillness {
  double ke = 0;     // kinetic energy per flowing particle (translation + rotation) at the end
  double first = 0;  // after the first chunk
  double peak = 0;   // its largest value at the end of any chunk
  double drift = 0;  // largest displacement of a particle over the whole run (unwrapped)
  double late = 0;   // largest displacement over the second half of the run
  double last = 0;   // largest displacement over the last chunk
};

// Runs `chunks` x 10^4 steps from `state`.
template <class Space>
Stillness hold(const EngineSetup& s, const EngineState& state, int chunks) {
  auto engine = restore_engine<Space>(s, state);
  const HostParticles& start = state.particles;
  auto moved = [&](const HostParticles& a, const HostParticles& b) {
    double most = 0;
    for (int i = 0; i < a.n; ++i)
      for (int d = 0; d < 3; ++d) {
        const double wrap = d < 2 ? s.box.length(d) * (a.image(i, d) - b.image(i, d)) : 0.0;
        most = std::max(most, std::fabs(a.x(i, d) - b.x(i, d) + wrap));
      }
    return most;
  };
  Stillness r;
  HostParticles before = start, middle = start;
  for (int k = 0; k < chunks; ++k) {
    engine->run(10000);
    const HostParticles now = engine->host_state();
    const Thermo t = engine->thermo();
    r.ke = (t.ke_trans + t.ke_rot) / t.n_flowing;
    if (k == 0) r.first = r.ke;
    r.peak = std::max(r.peak, r.ke);
    r.last = moved(now, before);
    r.drift = moved(now, start);
    r.late = moved(now, middle);
    if (k + 1 == chunks / 2) middle = now;
    before = now;
  }
  return r;
}

TYPED_TEST(Stability, PileBelowTheAngleOfReposeStaysAtRest) {
  EngineSetup s;
  const EngineState& start = pile_at_rest(s);
  // The paper's law for 10^5 steps (10 tau): the pile neither flows nor creeps. It is not silent:
  // with no rolling resistance, spheres rocking in their pockets are barely damped, so the kinetic
  // energy hovers around 1e-12 per particle (a flowing sphere has ~1e-2; a pile that sets off
  // reaches 1e-5 within a few tau), and a sphere near its Coulomb limit may slip once by ~1e-3 d
  // as the drag is removed. Creep is motion that goes on: over the second half of the run.
  const Stillness paper = hold<TypeParam>(s, start, 10);
  this->RecordProperty("paper_ke_peak", std::to_string(paper.peak));
  this->RecordProperty("paper_late", std::to_string(paper.late));
  EXPECT_LT(paper.peak, 1e-6) << "the pile set off";
  EXPECT_LT(paper.late, 1e-4) << "creep: a particle moved that far over the second half of the run";
  // With a weak drag (2 / tau) on top, every mode decays: the kinetic energy keeps falling
  // exponentially (to 1e-18 per sphere and below in 10 tau) and the positions freeze, so static
  // equilibrium is a fixed point of the integrator and the spring history: nothing drives a slow
  // drift.
  EngineSetup damped = s;
  damped.viscous_drag = 2.0;
  const Stillness still = hold<TypeParam>(damped, start, 10);
  this->RecordProperty("damped_ke", std::to_string(still.ke));
  this->RecordProperty("damped_late", std::to_string(still.late));
  EXPECT_LT(still.ke, 1e-14);
  EXPECT_LT(still.ke, 1e-4 * still.first) << "the decay stalled";
  EXPECT_LT(still.late, 1e-6) << "positions still change over the second half of the run";
  EXPECT_LT(still.last, 1e-8) << "positions still change over the last 10^4 steps";
}

}  // namespace repose::test
