// The event-driven engine against independent truths: root finding against brute-force
// sampling, each collision against the conservation laws and Walton's closed forms, flights under
// gravity against kinematics, and the elastic and inelastic gas against kinetic theory
// (Maxwell-Boltzmann, Carnahan-Starling, Haff with the Sonine correction; docs/physics.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/EventDrivenEngine.hpp"
#include "core/GasScene.hpp"
#include "core/HardSphereSystem.hpp"
#include "core/NumericalError.hpp"
#include "core/OverlapRemoval.hpp"
#include "core/PolynomialRoots.hpp"
#include "physics/Restitution.hpp"

namespace repose::test {

namespace {

// The first falling zero of f on [0, t1] by dense sampling and bisection: slow, obviously right.
double brute_force_first_zero(const Polynomial& f, double t1) {
  const int samples = 200000;
  const double h = t1 / samples;
  if (f(0) <= 0 && f(h * 1e-3) < f(0)) return 0;
  for (int k = 0; k < samples; ++k) {
    double a = k * h, b = a + h;
    if (f(a) > 0 && f(b) <= 0) {
      for (int it = 0; it < 200; ++it) {
        const double m = 0.5 * (a + b);
        (f(m) > 0 ? a : b) = m;
      }
      return b;
    }
  }
  return never;
}

HostParticles spheres(const std::vector<std::array<double, 6>>& xv, const std::vector<bool>& frozen = {}) {
  HostParticles p(int(xv.size()));
  for (int i = 0; i < p.n; ++i) {
    for (int d = 0; d < 3; ++d) { p.x(i, d) = xv[i][d]; p.v(i, d) = xv[i][3 + d]; }
    p.radius(i) = 0.5;
    p.mass(i) = 1.0;
    p.gid(i) = i;
    p.flag(i) = (!frozen.empty() && frozen[i]) ? Frozen : Flowing;
  }
  return p;
}

HardSphereSetup open_box(double g = 0, HardSphereRule rule = {}) {
  HardSphereSetup s;
  for (int d = 0; d < 3; ++d) { s.box.lo[d] = 0; s.box.hi[d] = 20; }
  s.gravity = {0, 0, -g};
  s.rule = rule;
  return s;
}

HardSphereSetup periodic_gas_setup(const Gas& gas, double e) {
  HardSphereSetup s;
  s.box = gas.box;
  s.periodic_z = true;
  s.rule.e = e;
  return s;
}

double temperature(const HardSphereSystem& sys) { return 2.0 * sys.kinetic_energy() / (3.0 * sys.size()); }

}  // namespace

TEST(PolynomialRoots, FindsTheFirstFallingZeroOfKnownQuartics) {
  Polynomial f;  // (t - 1)(t - 2)(t - 3)(t - 4): positive at 0, falls through zero at t = 1
  f.deg = 4;
  f.c[0] = 24; f.c[1] = -50; f.c[2] = 35; f.c[3] = -10; f.c[4] = 1;
  EXPECT_NEAR(first_falling_zero(f, 0, 10), 1.0, 1e-14);
  EXPECT_NEAR(first_falling_zero(f, 1.5, 10), 3.0, 1e-14);  // rises through 2: no entry there
  EXPECT_EQ(first_falling_zero(f, 4.5, 10), never);
  Polynomial g;  // (t - 1)^2 - 1e-12: a grazing pass that just touches
  g.deg = 2;
  g.c[0] = 1 - 1e-12; g.c[1] = -2; g.c[2] = 1;
  EXPECT_NEAR(first_falling_zero(g, 0, never), 1 - 1e-6, 1e-9);
  g.c[0] = 1 + 1e-12;  // just misses
  EXPECT_EQ(first_falling_zero(g, 0, never), never);
}

TEST(PolynomialRoots, AgreesWithBruteForceOnSpheresFallingOntoFixedSpheres) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 d0{u(rng) * 1.5, u(rng) * 1.5, 1.0 + std::fabs(u(rng))}, v{u(rng), u(rng), u(rng)}, half_g{0.1 * u(rng), 0, -0.5};
    if (norm2(d0) < 1.0) continue;
    Polynomial f;
    f.deg = 4;
    f.c[0] = norm2(d0) - 1; f.c[1] = 2 * dot(d0, v); f.c[2] = norm2(v) + 2 * dot(d0, half_g);
    f.c[3] = 2 * dot(v, half_g); f.c[4] = norm2(half_g);
    const double t = first_falling_zero(f, 0, 4.0), truth = brute_force_first_zero(f, 4.0);
    if (truth == never) { EXPECT_EQ(t, never) << trial; continue; }
    ++hits;
    EXPECT_NEAR(t, truth, 1e-9) << trial;
  }
  EXPECT_GT(hits, 50);  // the sample really exercises collisions
}

TEST(HardSphereCollision, ConservesMomentumAndDissipatesWhatTheRuleSays) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  HardSphereRule rule;
  rule.e = 0.7; rule.mu = 0.3; rule.beta0 = 0.4;
  int sticking = 0, sliding = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const double ra = 0.5 + 0.3 * std::fabs(u(rng)), rb = 0.5 + 0.3 * std::fabs(u(rng));
    const double ma = 1 + std::fabs(u(rng)), mb = 1 + std::fabs(u(rng));
    Vec3 n{u(rng), u(rng), u(rng)};
    n = (1 / std::sqrt(norm2(n))) * n;
    CollisionBody a{{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, 1 / ma, 1 / (0.4 * ma * ra * ra), ra};
    CollisionBody b{{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, 1 / mb, 1 / (0.4 * mb * rb * rb), rb};
    if (dot(a.v - b.v, n) <= 0) b.v += (dot(a.v - b.v, n) - 0.5) * n;  // make them approach
    const CollisionBody a0 = a, b0 = b;
    const Vec3 xa{0, 0, 0}, xb = (ra + rb) * n;
    auto energy = [&](const CollisionBody& p, const CollisionBody& q) {
      return 0.5 * norm2(p.v) / p.inv_mass + 0.5 * norm2(p.omega) / p.inv_inertia + 0.5 * norm2(q.v) / q.inv_mass +
             0.5 * norm2(q.omega) / q.inv_inertia;
    };
    auto angular = [&](const CollisionBody& p, const CollisionBody& q) {
      return cross(xa, (1 / p.inv_mass) * p.v) + (1 / p.inv_inertia) * p.omega + cross(xb, (1 / q.inv_mass) * q.v) +
             (1 / q.inv_inertia) * q.omega;
    };
    const double gn0 = dot(a.v - b.v, n);
    const CollisionOutcome out = collide(a, b, n, rule, false);
    const Vec3 p0 = (1 / a0.inv_mass) * a0.v + (1 / b0.inv_mass) * b0.v;
    const Vec3 p1 = (1 / a.inv_mass) * a.v + (1 / b.inv_mass) * b.v;
    EXPECT_NEAR(std::sqrt(norm2(p1 - p0)), 0, 1e-14);
    EXPECT_NEAR(std::sqrt(norm2(angular(a, b) - angular(a0, b0))), 0, 1e-13);
    EXPECT_NEAR(energy(a0, b0) - energy(a, b), out.dissipated(), 1e-13);
    EXPECT_NEAR(dot(a.v - b.v, n), -rule.e * gn0, 1e-13);
    // Walton: the tangential impulse is at most mu times the normal one, with equality when sliding.
    const double jn = std::fabs(dot(out.impulse, n)), jt = std::sqrt(norm2(out.impulse - dot(out.impulse, n) * n));
    EXPECT_LE(jt, rule.mu * jn * (1 + 1e-12));
    if (out.beta < rule.beta0) { ++sliding; EXPECT_NEAR(jt, rule.mu * jn, 1e-12); } else { ++sticking; }
  }
  EXPECT_GT(sliding, 100);
  EXPECT_GT(sticking, 100);
}

TEST(HardSphereCollision, GrossSlidingOnAFixedObstacleMatchesTheRigidBodyClosedForm) {
  HardSphereRule rule;
  rule.e = 0.6; rule.mu = 0.2; rule.beta0 = 1.0;
  const double vn = 1.0, vt = 3.0, m = 1.0, r = 0.5;  // vt / vn = 3 >= 7/2 mu (1 + e) = 1.12: slides
  CollisionBody ball{{vt, 0, -vn}, {0, 0, 0}, 1 / m, 1 / (0.4 * m * r * r), r}, wall;
  collide(ball, wall, {0, 0, -1}, rule, false);
  EXPECT_NEAR(ball.v.x - vt, -rule.mu * (1 + rule.e) * vn, 1e-14);
  EXPECT_NEAR(r * std::sqrt(norm2(ball.omega)), 2.5 * rule.mu * (1 + rule.e) * vn, 1e-14);
  EXPECT_NEAR(ball.v.z, rule.e * vn, 1e-14);
}

TEST(HardSphereCollision, VelocityDependentRestitutionIsElasticAtLowSpeed) {
  HardSphereRule rule;
  rule.e = 0.5; rule.v_bizon = 1.0;
  EXPECT_DOUBLE_EQ(rule.restitution(2.0), 0.5);
  EXPECT_NEAR(rule.restitution(1e-8), 1.0, 1e-5);
  EXPECT_NEAR(rule.restitution(0.5), 1 - 0.5 * std::pow(0.5, 0.75), 1e-15);
}

TEST(EventDriven, DropOntoAFrozenSphereHitsWhenKinematicsSaysAndReboundsWithE) {
  HardSphereRule rule;
  rule.e = 0.8;
  const double h = 2.0, g = 1.0;  // centre 2 above the touching height
  HardSphereSystem sys(open_box(g, rule), spheres({{10, 10, 10 + 1 + h, 0, 0, 0}, {10, 10, 10, 0, 0, 0}}, {false, true}));
  const double t_hit = std::sqrt(2 * h / g);
  sys.run_until(t_hit * (1 - 1e-9));
  EXPECT_EQ(sys.counters().obstacle, 0);
  sys.run_until(t_hit * (1 + 1e-9));
  EXPECT_EQ(sys.counters().obstacle, 1);
  // Rebound apex: e^2 h above the touching height, at t_hit + e v / g.
  const double v_hit = g * t_hit, t_apex = t_hit + rule.e * v_hit / g;
  sys.run_until(t_apex);
  HostParticles p(2);
  sys.copy_to(p);
  EXPECT_NEAR(p.x(0, 2) - 11, rule.e * rule.e * h, 1e-12);
  EXPECT_NEAR(p.v(0, 2), 0, 1e-12);
  EXPECT_NEAR(sys.dissipated(), 0.5 * (1 - rule.e * rule.e) * v_hit * v_hit, 1e-12);
}

TEST(EventDriven, OffCentreDropOntoAFrozenSphereUnderTiltedGravityMatchesBruteForce) {
  const Vec3 x0{10.3, 10.2, 12.5}, v0{-0.4, -0.1, 0.3}, xk{10, 10, 10}, g{0.4, 0, -0.9};
  HardSphereSetup s = open_box();
  s.gravity = g;
  HardSphereSystem sys(s, spheres({{x0.x, x0.y, x0.z, v0.x, v0.y, v0.z}, {xk.x, xk.y, xk.z, 0, 0, 0}}, {false, true}));
  Polynomial f;
  const Vec3 d0 = x0 - xk, hg = 0.5 * g;
  f.deg = 4;
  f.c[0] = norm2(d0) - 1; f.c[1] = 2 * dot(d0, v0); f.c[2] = norm2(v0) + 2 * dot(d0, hg);
  f.c[3] = 2 * dot(v0, hg); f.c[4] = norm2(hg);
  const double truth = brute_force_first_zero(f, 5.0);
  ASSERT_LT(truth, 5.0);
  sys.run_until(truth - 1e-8);
  EXPECT_EQ(sys.counters().obstacle, 0);
  sys.run_until(truth + 1e-8);
  EXPECT_EQ(sys.counters().obstacle, 1);
}

TEST(EventDriven, PeriodicFlightCrossesFacesAndKeepsTheUnwrappedPosition) {
  HardSphereSetup s = open_box();
  s.periodic_z = true;
  HardSphereSystem sys(s, spheres({{1, 2, 3, 3.7, -2.3, 1.9}}));
  sys.run_until(31.0);
  const Vec3 x = sys.unwrapped()[0];
  EXPECT_NEAR(x.x, 1 + 3.7 * 31, 1e-10);
  EXPECT_NEAR(x.y, 2 - 2.3 * 31, 1e-10);
  EXPECT_NEAR(x.z, 3 + 1.9 * 31, 1e-10);
  HostParticles p(1);
  sys.copy_to(p);
  for (int d = 0; d < 3; ++d) { EXPECT_GE(p.x(0, d), -1e-12); EXPECT_LE(p.x(0, d), 20 + 1e-12); }
  EXPECT_GT(sys.counters().cell, 100);
}

TEST(EventDriven, OverlappingStartIsRefusedNamingThePair) {
  try {
    HardSphereSystem sys(open_box(), spheres({{5, 5, 5, 0, 0, 0}, {5.9, 5, 5, 0, 0, 0}}));
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("gid 0 and 1"), std::string::npos) << e.what();
  }
}

TEST(EventDriven, InelasticCollapseIsCaughtAndTheTcModelPreventsIt) {
  HardSphereRule rule;
  rule.e = 0.5;
  HardSphereSetup s = open_box(1.0, rule);
  PlaneWall floor;
  floor.point = {0, 0, 1};
  s.walls.push_back(floor);
  const auto ball = spheres({{10, 10, 2.5, 0, 0, 0}});
  {
    HardSphereSystem sys(s, ball);
    EXPECT_THROW(sys.run_until(10.0), NumericalError);
  }
  s.rule.t_c = 1e-4;
  HardSphereSystem sys(s, ball);
  sys.run_until(10.0);
  EXPECT_GT(sys.counters().elastic_tc, 0);
  HostParticles p(1);
  sys.copy_to(p);
  EXPECT_GT(p.x(0, 2), 1.5 - 1e-9);  // still above the floor
  EXPECT_LT(sys.kinetic_energy() + sys.potential_energy() - 1.5, 1e-6);  // it came to rest on the floor
}

TEST(EventDriven, ElasticGasConservesEnergyToRoundOffOverTenMillionCollisions) {
  GasSpec spec;
  spec.cells = 6;  // 864 spheres
  spec.phi = 0.3;
  const Gas gas = build_gas(spec);
  HardSphereSystem sys(periodic_gas_setup(gas, 1.0), gas.particles);
  const double e0 = sys.kinetic_energy();
  double t = 0;
  while (sys.counters().collisions() < 10000000) sys.run_until(t += 50);
  EXPECT_NEAR(sys.kinetic_energy() / e0 - 1, 0, 1e-11);
  EXPECT_EQ(sys.dissipated(), 0.0);
}

TEST(EventDriven, ElasticGasRelaxesToMaxwellBoltzmann) {
  GasSpec spec;
  spec.cells = 8;  // 2048 spheres
  spec.phi = 0.2;
  const Gas gas = build_gas(spec);
  HardSphereSystem sys(periodic_gas_setup(gas, 1.0), gas.particles);
  std::vector<double> v;
  HostParticles p(gas.particles.n);
  for (int k = 1; k <= 20; ++k) {
    sys.run_until(2.0 * k);
    sys.copy_to(p);
    for (int i = 0; i < p.n; ++i)
      for (int d = 0; d < 3; ++d) v.push_back(p.v(i, d));
  }
  // Kolmogorov-Smirnov distance against the normal law of variance T = 1 (the lattice start had it).
  std::sort(v.begin(), v.end());
  double ks = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double cdf = 0.5 * std::erfc(-v[k] / std::sqrt(2.0));
    ks = std::max({ks, std::fabs(cdf - double(k) / v.size()), std::fabs(cdf - double(k + 1) / v.size())});
  }
  // Samples 2 time units apart are nearly independent (~10 collisions each); 122880 values.
  EXPECT_LT(ks, 0.01);
  double m2 = 0, m4 = 0;
  for (double x : v) { m2 += x * x; m4 += x * x * x * x; }
  m2 /= v.size(); m4 /= v.size();
  EXPECT_NEAR(m4 / (m2 * m2), 3.0, 0.05);  // Gaussian kurtosis
}

class CarnahanStarling : public ::testing::TestWithParam<double> {};

TEST_P(CarnahanStarling, CollisionalPressureAgreesWithinOnePercent) {
  const double phi = GetParam();
  GasSpec spec;
  spec.cells = 8;
  spec.phi = phi;
  const Gas gas = build_gas(spec);
  HardSphereSystem sys(periodic_gas_setup(gas, 1.0), gas.particles);
  sys.run_until(5.0);  // melt the lattice
  const double w0 = sys.virial()[0] + sys.virial()[4] + sys.virial()[8];
  const double span = 60.0 * 0.3 / phi;
  sys.run_until(5.0 + span);
  const double w = sys.virial()[0] + sys.virial()[4] + sys.virial()[8] - w0;
  const double n = sys.size(), volume = gas.box.length(0) * gas.box.length(1) * gas.box.length(2);
  const double T = temperature(sys);
  const double z_measured = 1.0 + w / (3.0 * span * n * T);
  const double g0 = (1 - phi / 2) / std::pow(1 - phi, 3), z_cs = 1 + 4 * phi * g0;
  EXPECT_NEAR(z_measured / z_cs, 1.0, 0.01) << "phi " << phi << " measured " << z_measured << " CS " << z_cs
                                            << " volume " << volume;
}

INSTANTIATE_TEST_SUITE_P(Phi, CarnahanStarling, ::testing::Values(0.1, 0.2, 0.3));

// Three independent gases of 2048 spheres, their temperatures averaged (the fluctuations of one
// are about 1%), compared with Haff's law until T has fallen to a quarter (t = t0): later the
// shear modes of this box grow (the start of clustering), and the kinetic energy they carry
// makes the measured T rise above the homogeneous law.
TEST(EventDriven, HomogeneousCoolingFollowsHaffsLawWithTheSonineCorrection) {
  const double e = 0.9, phi = 0.1, t_start = 2.0, step = 2.0;
  const int seeds = 3, points = 9;
  std::vector<double> T(points + 1, 0.0);
  double t0 = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    GasSpec spec;
    spec.cells = 8;
    spec.phi = phi;
    spec.seed = seed;
    const Gas gas = build_gas(spec);
    HardSphereSystem sys(periodic_gas_setup(gas, e), gas.particles);
    // Let the velocity distribution settle into the cooling state (a few collisions per
    // particle), then predict from there.
    sys.run_until(t_start);
    const double T0 = temperature(sys);
    const double g0 = (1 - phi / 2) / std::pow(1 - phi, 3);
    const double a2 = 16 * (1 - e) * (1 - 2 * e * e) / (81 - 17 * e + 30 * e * e * (1 - e));
    t0 = std::sqrt(pi) / (4 * phi * g0 * (1 - e * e) * std::sqrt(T0)) / (1 + 3 * a2 / 16);
    ASSERT_GT(t0, points * step);  // the comparison stops before t0
    for (int k = 0; k <= points; ++k) {
      const double t = k * step;
      sys.run_until(t_start + t);
      T[k] += temperature(sys) / (T0 / std::pow(1 + t / t0, 2)) / seeds;
    }
    EXPECT_NEAR(sys.dissipated() + sys.kinetic_energy(), 1.5 * gas.particles.n, 1e-9 * gas.particles.n);
  }
  for (int k = 0; k <= points; ++k) EXPECT_NEAR(T[k], 1.0, 0.02) << "t - t_start = " << k * step << " (t0 = " << t0 << ")";
}

// Soft to hard: a random overlapping packing (overlaps up to 5% of a diameter, across the periodic
// faces and against a frozen sphere and a wall) is separated; momenta and kinetic energy are
// untouched, no overlap remains, and no sphere moved much more than the largest overlap.
TEST(OverlapRemoval, SeparatesWithoutTouchingMomentaAndMovesLittle) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  GasSpec spec;
  spec.cells = 4;
  spec.phi = 0.4;
  Gas gas = build_gas(spec);
  HostParticles& p = gas.particles;
  for (int i = 0; i < p.n; ++i) {
    p.radius(i) = 0.5 * (1.0 + 0.1 * u(rng));  // swell: overlaps up to a few percent
    p.mass(i) = 1 + u(rng);
  }
  p.flag(0) = Frozen;
  PlaneWall floor;
  floor.point = {0, 0, 0.3};
  const std::vector<PlaneWall> walls{floor};
  HostParticles before(p.n);
  deep_copy_particles(before, p);
  const OverlapRemovalReport r = remove_overlaps(p, gas.box, false, walls);
  EXPECT_GT(r.pairs, 20);
  EXPECT_GT(r.max_overlap, 0.01);
  for (int i = 0; i < p.n; ++i)
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(p.v(i, d), before.v(i, d));
      EXPECT_EQ(p.omega(i, d), before.omega(i, d));
    }
  EXPECT_EQ(p.x(0, 0), before.x(0, 0));  // the frozen sphere stays
  EXPECT_LT(r.max_displacement, 3 * r.max_overlap);
  // No overlap left (brute force over all pairs and images).
  for (int i = 0; i < p.n; ++i) {
    if (p.flag(i) != Frozen) EXPECT_GE(p.x(i, 2) - floor.point.z, p.radius(i) * (1 - 1e-12));
    for (int j = i + 1; j < p.n; ++j) {
      if (p.flag(i) == Frozen && p.flag(j) == Frozen) continue;
      double r2 = 0;
      for (int d = 0; d < 3; ++d) {
        double dx = p.x(j, d) - p.x(i, d);
        if (d < 2) dx -= gas.box.length(d) * std::round(dx / gas.box.length(d));
        r2 += dx * dx;
      }
      EXPECT_GE(std::sqrt(r2), (p.radius(i) + p.radius(j)) * (1 - 1e-12)) << i << " " << j;
    }
  }
  // The hard-sphere engine accepts the result.
  HardSphereSetup s;
  s.box = gas.box;
  s.walls = walls;
  EXPECT_NO_THROW(HardSphereSystem(s, p));
}

// A gas of 500 rough inelastic spheres (phi = 0.2) in a periodic cube, run by the event-driven
// engine with gravity g at theta.
Gas rough_gas() {
  GasSpec spec;
  spec.cells = 5;
  spec.phi = 0.2;
  return build_gas(spec);
}
EngineSetup rough_gas_setup(const Gas& gas, Gravity gravity) {
  EngineSetup s;
  s.engine = "event_driven";
  s.box = gas.box;
  s.gravity = gravity;
  s.dt = 1e-3;
  s.event_driven.periodic_z = true;
  s.event_driven.rule.e = 0.9;
  s.event_driven.rule.mu = 0.4;
  s.event_driven.rule.beta0 = 0.3;
  return s;
}

// The analysis stage's contacts are the window's collisions: every flowing sphere's velocity
// change over the window is the sum of its contact forces times the window, divided by its mass
// (a gas without gravity or walls: collisions are all that act), and z counts them.
TEST(EventDrivenEngine, ContactsAreTheImpulsesOfTheWindow) {
  const Gas gas = rough_gas();
  EngineSetup s = rough_gas_setup(gas, {0.0, 0.0});
  s.event_driven.contact_window = 0.2;
  using Host = Kokkos::DefaultHostExecutionSpace;
  EventDrivenEngine<Host> engine(s, gas.particles, {});
  engine.run(500);
  const HostParticles before = engine.host_state();
  const long collisions0 = engine.system().counters().sphere;
  engine.run(200, true);  // exactly the window
  const HostParticles after = engine.host_state();
  const SampleView<Host> view = engine.sample_view();
  std::vector<Vec3> dv(after.n);
  int contacts = 0;
  for (int i = 0; i < after.n; ++i)
    for (int k = 0; k < view.list.count(i); ++k) {
      ASSERT_EQ(view.stats.pair_force(i, k, 4), 1.0);
      const int j = view.list.neigh(i, k);
      const Vec3 f{view.stats.pair_force(i, k, 0), view.stats.pair_force(i, k, 1), view.stats.pair_force(i, k, 2)};
      dv[i] += (0.2 / after.mass(i)) * f;
      dv[j] -= (0.2 / after.mass(j)) * f;
      ++contacts;
    }
  const long collisions = engine.system().counters().sphere - collisions0;
  ASSERT_GT(collisions, 100);
  EXPECT_LE(contacts, collisions);           // a pair that collided twice is one contact
  EXPECT_GE(contacts, 0.9 * collisions);
  for (int i = 0; i < after.n; ++i)
    for (int d = 0; d < 3; ++d)
      EXPECT_NEAR(after.v(i, d) - before.v(i, d), d == 0 ? dv[i].x : d == 1 ? dv[i].y : dv[i].z, 1e-12) << i;
  EXPECT_NEAR(engine.thermo().z_flowing, 2.0 * contacts / after.n, 1e-12);
}

// The thermo's centre-of-mass velocity through rough inelastic collisions in a periodic gas under
// tilted gravity: collisions exchange momentum and create none, so v_cm(t) = v_cm(0) + g t.
TEST(EventDrivenEngine, CentreOfMassFallsFreelyThroughCollisions) {
  const Gas gas = rough_gas();
  const EngineSetup s = rough_gas_setup(gas, {1.0, 24.0});
  double mass = 0, px = 0;
  for (int i = 0; i < gas.particles.n; ++i) {
    mass += gas.particles.mass(i);
    px += gas.particles.mass(i) * gas.particles.v(i, 0);
  }
  using Host = Kokkos::DefaultHostExecutionSpace;
  EventDrivenEngine<Host> engine(s, gas.particles, {});
  const Thermo t0 = engine.thermo();
  EXPECT_NEAR(t0.vx, px / mass, 1e-15);
  engine.run(4000);  // 4 time units
  ASSERT_GT(engine.system().counters().sphere, 2000);
  const Thermo t = engine.thermo();
  const Vec3 g = s.gravity.vector();
  EXPECT_NEAR(t.vx, t0.vx + 4 * g.x, 1e-12);
  EXPECT_NEAR(t.vy, t0.vy + 4 * g.y, 1e-12);
  EXPECT_NEAR(t.vz, t0.vz + 4 * g.z, 1e-12);
}

}  // namespace repose::test
