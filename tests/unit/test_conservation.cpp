// Conservation laws and rigid-body truths: the elastic frictionless gas conserves energy, the
// energy ledger of a frictional chute closes with an error that converges as dt^2, a colliding gas's
// centre of mass falls freely, and a sphere on an incline rolls (a = 5/7 g sin theta) or slides (a = g (sin theta - mu cos theta)).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "Backends.hpp"
#include "SceneHelpers.hpp"
#include "core/ChuteScene.hpp"

namespace repose::test {

template <class Space>
class Conservation : public ::testing::Test {};
TYPED_TEST_SUITE(Conservation, Backends, BackendName);

// An elastic frictionless gas between two walls. Velocity Verlet's energy error is bounded while
// nothing collides; each contact onset (a kink in the potential) adds an error of about
// 5e-4 (dt/t_c * 50)^2 of the collision's energy with a random sign. So the relative drift over
// 10^5 steps is below 1e-6 only when dt <= t_c/500 (checked here) and about 1e-4 at the default
// dt = t_c/50 (checked to be within that and second order in dt).
template <class Space>
double gas_drift(double dt, long steps) {
  EngineSetup s = free_space(8, 8);
  s.friction = false;
  s.params.gamma_n = 0.0;
  s.dt = dt;
  PlaneWall floor, ceiling;
  floor.params = ceiling.params = s.params;
  ceiling.point = {0, 0, 8};
  ceiling.normal = {0, 0, -1};
  s.walls = {floor, ceiling};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Ball> balls;
  for (int i = 0; i < 5; ++i) for (int j = 0; j < 5; ++j) for (int k = 0; k < 6; ++k)
    balls.push_back({{0.8 + 1.6 * i, 0.8 + 1.6 * j, 0.8 + 1.3 * k}, {u(rng), u(rng), u(rng)}});
  auto engine = make_engine<Space>(s, make_particles(balls));
  const Thermo t0 = engine->thermo();
  engine->run(steps);
  const Thermo t = engine->thermo();
  EXPECT_EQ(t.diss_normal, 0.0);
  return std::fabs(t.ke_trans + t.elastic - (t0.ke_trans + t0.elastic)) / (t0.ke_trans + t0.elastic);
}

TYPED_TEST(Conservation, ElasticGasConservesEnergy) {
  EXPECT_LT(gas_drift<TypeParam>(1e-5, 100000), 1e-6);      // t_c/500, 10^5 steps
  const double coarse = gas_drift<TypeParam>(1e-4, 20000);  // default dt, 2 tau
  const double fine = gas_drift<TypeParam>(2.5e-5, 80000);  // dt / 4, the same 2 tau
  EXPECT_LT(coarse, 5e-4);
  EXPECT_LT(fine, coarse / 6) << "coarse " << coarse << " fine " << fine;
}

// The thermo's centre-of-mass velocity is the momentum over the mass (brute force at the start),
// and contacts exchange momentum without creating any: a colliding frictional gas of two sizes,
// periodic in x and y and open in z, falls as one body, v_cm(t) = v_cm(0) + g t.
TYPED_TEST(Conservation, CentreOfMassFallsFreely) {
  EngineSetup s = free_space(8, 8);
  s.gravity = {1.0, 24.0};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Ball> balls;
  for (int i = 0; i < 5; ++i) for (int j = 0; j < 5; ++j) for (int k = 0; k < 6; ++k) {
    balls.push_back({{0.8 + 1.6 * i, 0.8 + 1.6 * j, 0.8 + 1.3 * k}, {u(rng), u(rng), u(rng)}});
    balls.back().radius = (i + j + k) % 2 ? 0.5 : 0.35;
  }
  const HostParticles start = make_particles(balls);
  double mass = 0, p[3] = {0, 0, 0};
  for (int i = 0; i < start.n; ++i) {
    mass += start.mass(i);
    for (int d = 0; d < 3; ++d) p[d] += start.mass(i) * start.v(i, d);
  }
  auto engine = make_engine<TypeParam>(s, start);
  const Thermo t0 = engine->thermo();
  EXPECT_NEAR(t0.vx, p[0] / mass, 1e-15);
  EXPECT_NEAR(t0.vy, p[1] / mass, 1e-15);
  EXPECT_NEAR(t0.vz, p[2] / mass, 1e-15);
  const long steps = 20000;  // 2 tau
  engine->run(steps);
  const Thermo t = engine->thermo();
  const double time = steps * s.dt;
  const Vec3 g = s.gravity.vector();
  EXPECT_NEAR(t.vx, t0.vx + g.x * time, 1e-12);
  EXPECT_NEAR(t.vy, t0.vy + g.y * time, 1e-12);
  EXPECT_NEAR(t.vz, t0.vz + g.z * time, 1e-12);
  // The spheres did collide: many are off their free flight.
  const HostParticles end = engine->host_state();
  int deflected = 0;
  for (int i = 0; i < end.n; ++i) deflected += std::fabs(end.v(i, 0) - start.v(i, 0) - g.x * time) > 1e-3;
  EXPECT_GT(deflected, start.n / 4);
}

// A small frictional chute (150 spheres on a 6 x 5 base) at 24 degrees, and its setup.
Scene small_chute() {
  ChuteSpec spec;
  spec.lx = 6; spec.ly = 5; spec.n_flowing = 150; spec.seed = 3;
  return build_chute(spec);
}
EngineSetup setup_at_24(const Scene& scene) {
  EngineSetup s;
  s.box = scene.box;
  s.walls = scene.walls(s.params);
  s.gravity = {1.0, 24.0};
  return s;
}

// The ledger on a frictional flow: E = kinetic + rotational + gravitational + elastic + dissipated
// stays constant up to the integrator's error, which shrinks about 4x when dt halves.
template <class Space>
double ledger_residual(const Scene& scene, double dt, double time) {
  EngineSetup s = setup_at_24(scene);
  s.dt = dt;
  auto engine = make_engine<Space>(s, scene.particles);
  engine->run(long(0.5 / dt));  // let the fill collapse onto the base first
  const double e0 = engine->thermo().total();
  engine->run(long(time / dt));
  const Thermo t = engine->thermo();
  EXPECT_GT(t.diss_normal, 0.0);
  EXPECT_GT(t.diss_tangential, 0.0);
  EXPECT_GT(t.diss_sliding, 0.0);
  const double dissipated = t.diss_normal + t.diss_tangential + t.diss_sliding;
  return std::fabs(t.total() - e0) / dissipated;
}

TYPED_TEST(Conservation, EnergyLedgerClosesAtSecondOrder) {
  const Scene scene = small_chute();
  const double coarse = ledger_residual<TypeParam>(scene, 2e-4, 1.0);
  const double fine = ledger_residual<TypeParam>(scene, 1e-4, 1.0);
  EXPECT_LT(coarse, 2e-3) << "coarse " << coarse << " fine " << fine;
  EXPECT_LT(fine, 0.35 * coarse) << "coarse " << coarse << " fine " << fine;
}

// Switching the ledger off (run.energy_ledger = false) removes only its bookkeeping: the same
// chute gives the same positions, velocities and spins to the last bit, and its thermo reports the
// dissipation as not booked (NaN).
TYPED_TEST(Conservation, LedgerOffLeavesTheTrajectoryUnchanged) {
  const Scene scene = small_chute();
  EngineSetup s = setup_at_24(scene);
  auto with = make_engine<TypeParam>(s, scene.particles);
  s.energy_ledger = false;
  auto without = make_engine<TypeParam>(s, scene.particles);
  with->run(8000);
  without->run(8000);
  const HostParticles a = with->host_state(), b = without->host_state();
  int moved = 0;
  for (int i = 0; i < a.n; ++i)
    for (int d = 0; d < 3; ++d) {
      ASSERT_EQ(a.x(i, d), b.x(i, d)) << "particle " << i;
      ASSERT_EQ(a.v(i, d), b.v(i, d)) << "particle " << i;
      ASSERT_EQ(a.omega(i, d), b.omega(i, d)) << "particle " << i;
      moved += a.x(i, d) != scene.particles.x(i, d);
    }
  EXPECT_GT(moved, 300);  // the fill has fallen and flows: the comparison is not of a still scene
  const Thermo on = with->thermo(), off = without->thermo();
  EXPECT_GT(on.diss_normal, 0.0);
  EXPECT_GT(on.diss_sliding, 0.0);
  EXPECT_TRUE(std::isnan(off.diss_normal));  // not booked, and the thermo says so
  EXPECT_TRUE(std::isnan(off.diss_tangential));
  EXPECT_TRUE(std::isnan(off.diss_sliding));
  EXPECT_EQ(on.elastic, off.elastic);
}

// A sphere resting on a flat wall under tilted gravity (mu = 0.2, so rolling below
// tan(theta) = 7/2 mu = 0.7, about 35 degrees).
template <class Space>
double incline_acceleration(double theta, double mu) {
  EngineSetup s = free_space();
  s.gravity = {1.0, theta};
  s.params.mu = mu;
  PlaneWall floor; floor.params = s.params;
  s.walls = {floor};
  const double rest = 0.5 - std::cos(theta * pi / 180) / s.params.kn;  // static overlap m g cos / k
  auto engine = make_engine<Space>(s, make_particles({Ball{{5, 5, rest}}}));
  engine->run(5000);  // let the contact transients die out
  const double v0 = engine->host_state().v(0, 0);
  engine->run(20000);
  return (engine->host_state().v(0, 0) - v0) / (20000 * s.dt);
}

TYPED_TEST(Conservation, SphereOnInclineRollsOrSlides) {
  const double mu = 0.2;
  for (double theta : {10.0, 25.0}) {
    const double a = incline_acceleration<TypeParam>(theta, mu);
    EXPECT_NEAR(a / (5.0 / 7.0 * std::sin(theta * pi / 180)), 1.0, 1e-3) << "rolling at " << theta;
  }
  for (double theta : {45.0, 60.0}) {
    const double t = theta * pi / 180;
    const double a = incline_acceleration<TypeParam>(theta, mu);
    EXPECT_NEAR(a / (std::sin(t) - mu * std::cos(t)), 1.0, 1e-3) << "sliding at " << theta;
  }
}

}  // namespace repose::test
