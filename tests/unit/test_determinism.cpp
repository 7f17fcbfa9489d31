// Bitwise determinism: the same chute on Serial (one thread) and OpenMP (several threads) gives the
// same bits, and every pair force is exactly antisymmetric.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <numeric>
#include "core/PermuteRows.hpp"
#include <random>

#include "Backends.hpp"
#include "SceneHelpers.hpp"
#include "core/ChuteScene.hpp"
#include "core/SoftSphereEngine.hpp"

namespace repose::test {

inline Scene small_chute() {
  ChuteSpec spec;
  spec.lx = 8; spec.ly = 5; spec.n_flowing = 300; spec.seed = 11;
  return build_chute(spec);
}

inline EngineSetup chute_setup(const Scene& scene, double theta) {
  EngineSetup s;
  s.box = scene.box;
  s.walls = scene.walls(s.params);
  s.gravity = {1.0, theta};
  return s;
}

template <class Space>
HostParticles run_chute(const Scene& scene, long steps) {
  auto engine = make_engine<Space>(chute_setup(scene, 24.0), scene.particles);
  engine->run(steps);
  return engine->host_state();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

#if defined(KOKKOS_ENABLE_SERIAL) && defined(KOKKOS_ENABLE_OPENMP) && !defined(REPOSE_FORCE_SERIAL)
TEST(Determinism, SerialAndOpenMPGiveTheSameBits) {
  ASSERT_GE(Kokkos::OpenMP::impl_thread_pool_size(), 2) << "run with OMP_NUM_THREADS >= 2";
  const Scene scene = small_chute();
  const HostParticles a = run_chute<Kokkos::Serial>(scene, 3000);
  const HostParticles b = run_chute<Kokkos::OpenMP>(scene, 3000);
  int differing = 0;
  double moved = 0;
  for (int i = 0; i < a.n; ++i)
    for (int d = 0; d < 3; ++d) {
      differing += !same_bits(a.x(i, d), b.x(i, d)) + !same_bits(a.v(i, d), b.v(i, d)) +
                   !same_bits(a.omega(i, d), b.omega(i, d));
      moved = std::max(moved, std::fabs(a.x(i, d) - scene.particles.x(i, d)));
    }
  EXPECT_GT(moved, 0.01);  // the flow really moved
  EXPECT_EQ(differing, 0);
}
#endif

template <class Space>
class PairForces : public ::testing::Test {};
TYPED_TEST_SUITE(PairForces, Backends, BackendName);

// Two spheres in random overlapping configurations with random velocities and spins, gids in
// either order: f_0 == -f_1 bit for bit, for every law (rolling resistance included).
template <class Space, class Law>
void check_antisymmetry(const char* normal, bool friction, double mu_roll = 0.0) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  int touching = 0;
  for (int trial = 0; trial < 50; ++trial) {
    EngineSetup s = free_space();
    s.normal_model = normal;
    s.friction = friction;
    s.params.mu_roll = mu_roll;
    s.dt = 1e-5;
    Ball a{{10, 10, 10}, {u(rng), u(rng), u(rng)}, {5 * u(rng), 5 * u(rng), 5 * u(rng)}, 0.5 + 0.1 * u(rng)};
    Vec3 dir{u(rng), u(rng), u(rng)};
    dir = (1.0 / std::sqrt(norm2(dir))) * dir;
    Ball b{{0, 0, 0}, {u(rng), u(rng), u(rng)}, {5 * u(rng), 5 * u(rng), 5 * u(rng)}, 0.5 + 0.1 * u(rng)};
    const double dist = (a.radius + b.radius) * (1 - 0.01 * (1 + u(rng)));
    for (int d = 0; d < 3; ++d) b.x[d] = a.x[d] + dist * (&dir.x)[d];
    HostParticles p = make_particles({a, b});
    if (trial % 2) std::swap(p.gid(0), p.gid(1));
    SoftSphereEngine<Space, Law, false> engine(s, p, {});
    engine.run(5);  // builds up a tangential spring
    const HostParticles r = engine.host_state();
    // Exact equality (== on doubles: every bit, except that +0 equals -0 for pairs that separated).
    for (int d = 0; d < 3; ++d) EXPECT_EQ(r.f(0, d), -r.f(1, d)) << "trial " << trial << " component " << d;
    touching += r.f(0, 0) != 0.0;
  }
  EXPECT_GT(touching, 40);
}

TYPED_TEST(PairForces, ExactlyAntisymmetric) {
  check_antisymmetry<TypeParam, HookeHistory>("hooke", true);
  check_antisymmetry<TypeParam, HertzHistory>("hertz", true);
  check_antisymmetry<TypeParam, HookeFrictionless>("hooke", false);
  check_antisymmetry<TypeParam, HertzRolling>("hertz", true, 0.1);
}

}  // namespace repose::test

namespace repose::test {

template <class Space>
class Reordering : public ::testing::Test {};
TYPED_TEST_SUITE(Reordering, Backends, BackendName);

// Sorting the particles in memory at every neighbour build, or never, gives the same trajectory
// bit for bit: forces are summed in partner-gid order and springs are keyed by gids, not slots.
TYPED_TEST(Reordering, SpatialSortDoesNotChangeTheTrajectory) {
  Scene scene = small_chute();
  // Scramble the memory order first (gids unchanged), so the sort has real work to do.
  {
    using Host = Kokkos::DefaultHostExecutionSpace;
    HostParticles& p = scene.particles;
    Kokkos::View<int*, Host::memory_space> perm("perm", p.n);
    std::vector<int> order(p.n);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), std::mt19937(3));
    for (int i = 0; i < p.n; ++i) perm(i) = order[i];
    permute_rows<Host>(p.x, perm); permute_rows<Host>(p.v, perm); permute_rows<Host>(p.radius, perm);
    permute_rows<Host>(p.mass, perm); permute_rows<Host>(p.gid, perm); permute_rows<Host>(p.flag, perm);
  }
  auto run = [&](int sort_every) {
    EngineSetup s = chute_setup(scene, 24.0);
    s.sort_every = sort_every;
    auto engine = make_engine<TypeParam>(s, scene.particles);
    engine->run(12000);
    EXPECT_GT(engine->neighbor_builds(), 5);
    return engine->host_state();
  };
  const HostParticles sorted = run(1), unsorted = run(0);
  std::map<std::int64_t, int> where;
  for (int i = 0; i < sorted.n; ++i) where[sorted.gid(i)] = i;
  int moved = 0, differing = 0;
  for (int i = 0; i < unsorted.n; ++i) {
    const int k = where.at(unsorted.gid(i));
    moved += k != i;
    for (int d = 0; d < 3; ++d)
      differing += !same_bits(sorted.x(k, d), unsorted.x(i, d)) + !same_bits(sorted.v(k, d), unsorted.v(i, d)) +
                   !same_bits(sorted.omega(k, d), unsorted.omega(i, d));
  }
  EXPECT_GT(moved, sorted.n / 2);  // the sort really reordered the particles
  EXPECT_EQ(differing, 0);
}

}  // namespace repose::test
