// Binary impacts against the closed forms of physics/Restitution.hpp (the reference sheet):
// restitution and contact time of Hooke (attractive and clipped), elastic Hertz, sphere on a wall,
// and the rigid-body gross-sliding limit of an oblique impact.
#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>

#include "Backends.hpp"
#include "SceneHelpers.hpp"
#include "physics/MaterialHertz.hpp"
#include "physics/Restitution.hpp"

namespace repose::test {

template <class Space>
class Impacts : public ::testing::Test {};
TYPED_TEST_SUITE(Impacts, Backends, BackendName);

struct ImpactResult {
  double restitution, contact_time, max_overlap;
  HostParticles final_state;
};

// Two equal spheres (or one sphere and a wall at z = 0) approach head-on at relative speed v0.
// `phase` shifts the moment of first touch within a time step (0..1). The contact time is measured
// on the overlap (a smooth function of time), interpolated linearly between steps; with a clipped
// force the contact ends where the force reaches zero, interpolated likewise.
template <class Space>
ImpactResult head_on(EngineSetup s, double v0, bool wall, double phase = 0.0, double tangential_speed = 0.0) {
  std::vector<Ball> balls;
  const double gap = v0 * s.dt * (10.0 + phase);
  if (wall) {
    balls.push_back({{10, 10, 0.5 + gap}, {tangential_speed, 0, -v0}});
    PlaneWall w; w.params = s.params;
    s.walls.push_back(w);
  } else {
    balls.push_back({{10, 10, 10 - 0.5 - gap / 2}, {0.5 * tangential_speed, 0, 0.5 * v0}});
    balls.push_back({{10, 10, 10 + 0.5 + gap / 2}, {-0.5 * tangential_speed, 0, -0.5 * v0}});
  }
  auto engine = make_engine<Space>(s, make_particles(balls));
  auto overlap_of = [&](const HostParticles& p) { return wall ? 0.5 - p.x(0, 2) : 1.0 - (p.x(1, 2) - p.x(0, 2)); };
  // The unclipped spring-dashpot force, whose zero is the end of a clipped contact.
  auto spring_dashpot = [&](const HostParticles& p, double overlap) {
    const double closing = wall ? -p.v(0, 2) : p.v(0, 2) - p.v(1, 2);
    return s.params.kn * overlap + (wall ? 1.0 : 0.5) * s.params.gamma_n * closing;
  };
  double t_on = -1, t_off = -1, prev_overlap = overlap_of(make_particles(balls)), prev_f = 0, max_overlap = 0;
  for (int step = 1; step < 100000 && t_off < 0; ++step) {
    engine->run(1);
    const HostParticles p = engine->host_state();
    const double overlap = overlap_of(p), t = step * s.dt;
    const double f = spring_dashpot(p, overlap);
    max_overlap = std::max(max_overlap, overlap);
    if (t_on < 0 && overlap > 0) t_on = t - s.dt * overlap / (overlap - prev_overlap);
    if (t_on >= 0 && t_off < 0) {
      if (s.params.limit_damping && f <= 0 && prev_f > 0) t_off = t - s.dt * f / (f - prev_f);
      if (!s.params.limit_damping && overlap <= 0) t_off = t - s.dt * overlap / (overlap - prev_overlap);
    }
    prev_overlap = overlap;
    prev_f = f;
  }
  engine->run(50);
  const HostParticles p = engine->host_state();
  const double v_after = wall ? p.v(0, 2) : p.v(1, 2) - p.v(0, 2);
  return {v_after / v0, t_off - t_on, max_overlap, p};
}

// Velocity Verlet with a force that switches on inside a step has an O(dt) error that depends on
// where in the step the contact starts: at the default dt = t_c/50 a single impact is within
// +-0.4% of the closed form, and the average over contact phases within 0.2% (LAMMPS, with the same
// scheme, has the same error). These bounds are checked over 8 phases.
template <class Space>
void expect_restitution(const EngineSetup& s, bool wall, double e, double tc) {
  double mean_e = 0, mean_tc = 0;
  const int phases = 8;
  for (int k = 0; k < phases; ++k) {
    const auto r = head_on<Space>(s, 1.0, wall, (k + 0.5) / phases);
    EXPECT_NEAR(r.restitution / e, 1.0, 4e-3) << "phase " << k;
    EXPECT_NEAR(r.contact_time / tc, 1.0, 4e-3) << "phase " << k;
    mean_e += r.restitution / phases;
    mean_tc += r.contact_time / phases;
  }
  EXPECT_NEAR(mean_e / e, 1.0, 2e-3);
  EXPECT_NEAR(mean_tc / tc, 1.0, 2e-3);
}

constexpr double meff_pair = 0.5, meff_wall = 1.0;

TYPED_TEST(Impacts, HookeRestitutionAndContactTime) {
  EngineSetup s = free_space();
  s.friction = false;
  const double e = hooke_restitution(s.params.kn, s.params.gamma_n, meff_pair);
  EXPECT_NEAR(e, 0.8831, 1e-4);  // the paper's value
  expect_restitution<TypeParam>(s, false, e, hooke_contact_time(s.params.kn, s.params.gamma_n, meff_pair));
}

TYPED_TEST(Impacts, HookeClippedRestitution) {
  EngineSetup s = free_space();
  s.params.limit_damping = true;
  const double e = hooke_restitution_clipped(s.params.kn, s.params.gamma_n, meff_pair);
  EXPECT_NEAR(e, 0.8859, 1e-4);  // the reference sheet's value for the clipped force
  expect_restitution<TypeParam>(s, false, e, hooke_contact_time_clipped(s.params.kn, s.params.gamma_n, meff_pair));
}

TYPED_TEST(Impacts, HookeSphereOnWall) {
  EngineSetup s = free_space();
  const double e = hooke_restitution(s.params.kn, s.params.gamma_n, meff_wall);
  EXPECT_NEAR(e, 0.839, 1e-3);
  expect_restitution<TypeParam>(s, true, e, hooke_contact_time(s.params.kn, s.params.gamma_n, meff_wall));
}

// Dividing the time step by 4 divides the worst single-impact error by about 4 (first order in dt).
TYPED_TEST(Impacts, HookeErrorFallsWithTimeStep) {
  EngineSetup s = free_space();
  s.friction = false;
  const double e = hooke_restitution(s.params.kn, s.params.gamma_n, meff_pair);
  auto worst = [&](double dt) {
    s.dt = dt;
    double w = 0;
    for (int k = 0; k < 8; ++k) w = std::max(w, std::fabs(head_on<TypeParam>(s, 1.0, false, (k + 0.5) / 8).restitution / e - 1));
    return w;
  };
  const double coarse = worst(1e-4), fine = worst(2.5e-5);
  EXPECT_GT(coarse, 1e-3);  // the effect is real at the default step...
  EXPECT_LT(fine, 0.35 * coarse);  // ...and first order
}

TYPED_TEST(Impacts, HertzElasticOverlapAndContactTime) {
  for (const bool wall : {false, true}) {
    EngineSetup s = free_space();
    s.normal_model = "hertz";
    s.params = hertz_material_params(1.0e6, 0.3, 0.0, 0.0, wall);
    s.friction = false;
    const double v0 = 1.0, meff = wall ? meff_wall : meff_pair, rstar = wall ? 0.5 : 0.25;
    const double estar = 0.75 * s.params.kn;
    const double tc = hertz_contact_time(estar, rstar, meff, v0);
    s.dt = tc / 100;
    const auto r = head_on<TypeParam>(s, v0, wall);
    EXPECT_NEAR(r.restitution, 1.0, 2e-3) << "wall " << wall;
    EXPECT_NEAR(r.contact_time / tc, 1.0, 2e-3) << "wall " << wall;
    EXPECT_NEAR(r.max_overlap / hertz_max_overlap(estar, rstar, meff, v0), 1.0, 2e-3) << "wall " << wall;
  }
}

// Oblique impact on a wall with v_t / v_n well above 7/2 mu (1 + e): the sphere slides throughout,
// and the rigid-body impulse gives dv_t = -mu (1 + e) v_n and R dw = 5/2 mu (1 + e) v_n.
TYPED_TEST(Impacts, ObliqueGrossSliding) {
  EngineSetup s = free_space();
  s.params.mu = 0.1;
  // Clipped normal force: with an attractive tail the Coulomb cap mu |F_n| would act on a negative
  // F_n too, which the rigid-body impulse picture does not have.
  s.params.limit_damping = true;
  const double vn = 1.0, vt = 3.0;
  const auto r = head_on<TypeParam>(s, vn, true, 0.5, vt);
  const double e = r.restitution;
  const auto& p = r.final_state;
  const double dvt = p.v(0, 0) - vt;
  EXPECT_NEAR(dvt / (-s.params.mu * (1 + e) * vn), 1.0, 5e-3);
  EXPECT_NEAR(0.5 * std::fabs(p.omega(0, 1)) / (2.5 * s.params.mu * (1 + e) * vn), 1.0, 5e-3);
}

// A sphere rolling without slipping on a flat wall under vertical gravity: without rolling
// resistance it keeps its speed; with it (torque mu_roll R m g) it decelerates at 5/7 mu_roll g
// (m a = -F, I a / R = F R - M). Measured between t = 0.2 (the rest overlap has settled) and 1.2.
template <class Space>
double rolling_deceleration(double mu_roll) {
  EngineSetup s = free_space();
  s.gravity = {1.0, 0.0};
  s.params.mu_roll = mu_roll;
  PlaneWall w;
  w.params = s.params;
  s.walls.push_back(w);
  const double v0 = 1.0, r = 0.5, rest = 1.0 / s.params.kn;  // m g / k_n
  Ball b{{10, 10, r - rest}, {v0, 0, 0}, {0, v0 / r, 0}};
  auto engine = make_engine<Space>(s, make_particles({b}));
  engine->run(2000);
  const double v1 = engine->host_state().v(0, 0);
  engine->run(10000);
  const HostParticles p = engine->host_state();
  EXPECT_NEAR(p.omega(0, 1) * r / p.v(0, 0), 1.0, 1e-3) << "the sphere must still roll without slipping";
  return (p.v(0, 0) - v1) / (10000 * s.dt);
}

TYPED_TEST(Impacts, RollingResistanceStopsARollingSphere) {
  EXPECT_NEAR(rolling_deceleration<TypeParam>(0.0), 0.0, 1e-6);
  for (double mu_roll : {0.02, 0.1}) {
    const double a = rolling_deceleration<TypeParam>(mu_roll);
    std::printf("mu_roll %.2f: deceleration %.6f, closed form %.6f\n", mu_roll, -a, 5.0 / 7.0 * mu_roll);
    EXPECT_NEAR(a / (-5.0 / 7.0 * mu_roll), 1.0, 1e-3) << "mu_roll " << mu_roll;
  }
}

}  // namespace repose::test
