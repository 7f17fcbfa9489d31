// The Verlet list against brute force, its canonical row order, the skin rebuild criterion,
// and contact history keyed by global ids across rebuilds and particle reordering.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "Backends.hpp"
#include "SceneHelpers.hpp"
#include "core/SoftSphereEngine.hpp"

namespace repose::test {

template <class Space>
class Neighbors : public ::testing::Test {};
TYPED_TEST_SUITE(Neighbors, Backends, BackendName);

// A random polydisperse (1:5 in radius) cloud in a small periodic box, a few frozen spheres among them.
inline HostParticles random_cloud(int n, double lx, double ly, double lz, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Ball> b(n);
  for (auto& ball : b) {
    ball.x[0] = lx * u(rng); ball.x[1] = ly * u(rng); ball.x[2] = lz * u(rng);
    ball.radius = 0.1 + 0.4 * u(rng);
    ball.frozen = u(rng) < 0.1;
  }
  HostParticles p = make_particles(b);
  // Scramble the gids so that local index order and gid order differ.
  std::vector<std::int64_t> ids(n);
  for (int i = 0; i < n; ++i) ids[i] = 1000 + 7 * i;
  std::shuffle(ids.begin(), ids.end(), rng);
  for (int i = 0; i < n; ++i) p.gid(i) = ids[i];
  return p;
}


template <class Space>
std::set<std::pair<int, int>> brute_force_pairs(const HostParticles& p, const Box& box, double skin) {
  std::set<std::pair<int, int>> pairs;
  for (int i = 0; i < p.n; ++i) {
    if (p.flag(i) == Frozen) continue;
    for (int j = 0; j < p.n; ++j) {
      if (j == i) continue;
      Vec3 d{p.x(i, 0) - p.x(j, 0), p.x(i, 1) - p.x(j, 1), p.x(i, 2) - p.x(j, 2)};
      box.minimum_image(d);
      const double rc = p.radius(i) + p.radius(j) + skin;
      if (norm2(d) < rc * rc) pairs.insert({i, j});
    }
  }
  return pairs;
}

TYPED_TEST(Neighbors, MatchesBruteForceAndIsSortedByGid) {
  EngineSetup s = free_space(6.0, 5.0);
  s.skin = 0.15;
  s.check_every = 1000000;  // the random cloud overlaps heavily; only the list is under test
  s.sort_every = 0;         // keep the input order: the test indexes the host copy
  s.dt = 1e-6;
  const HostParticles p = random_cloud(600, 6.0, 5.0, 4.0, 3);
  SoftSphereEngine<TypeParam, HookeHistory, false> engine(s, p, {});
  auto& list = engine.neighbor_list();
  auto neigh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.neigh);
  auto count = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.count);
  auto lower = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.lower);
  std::set<std::pair<int, int>> found;
  for (int i = 0; i < p.n; ++i) {
    int below = 0;  // partners with a lower gid than i: the kernel's side of each pair
    for (int k = 0; k < count(i); ++k) {
      found.insert({i, neigh(i, k)});
      if (k > 0) EXPECT_LT(p.gid(neigh(i, k - 1)), p.gid(neigh(i, k))) << "row " << i << " not in gid order";
      below += p.gid(neigh(i, k)) < p.gid(i);
    }
    EXPECT_EQ(lower(i), below) << "row " << i;
  }
  const auto truth = brute_force_pairs<TypeParam>(p, s.box, s.skin);
  EXPECT_GT(truth.size(), 1000u);
  EXPECT_EQ(found, truth);
}

TYPED_TEST(Neighbors, RebuildsOnlyWhenHalfTheSkinIsUsed) {
  EngineSetup s = free_space(10.0, 10.0);
  s.skin = 0.2;
  // One particle moving at speed 1: rebuilds every skin/2 / (v dt) = 1000 steps.
  std::vector<Ball> b{{{5, 5, 5}, {1.0, 0, 0}}};
  auto engine = make_engine<TypeParam>(s, make_particles(b));
  const int initial = engine->neighbor_builds();
  engine->run(999);
  EXPECT_EQ(engine->neighbor_builds(), initial);
  engine->run(2);
  EXPECT_EQ(engine->neighbor_builds(), initial + 1);
}

// Writes key(gid_i, gid_j) into the first component of every spring (a free function: CUDA
// lambdas cannot live in a test body).
template <class Space>
void fill_spring_keys(const NeighborList<Space>& list, const Particles<Space>& dev) {
  const auto gid = dev.gid;
  const auto nl = list.neigh;
  const auto cnt = list.count;
  const auto sh = list.shear;
  Kokkos::parallel_for(Kokkos::RangePolicy<Space>(0, dev.n), KOKKOS_LAMBDA(int i) {
    for (int k = 0; k < cnt(i); ++k) sh(i, k, 0) = double(gid(i) * 100003 + gid(nl(i, k)));
  });
}

// History follows the pair, not the slot: fill every spring with a value derived from the two gids,
// move the particles, rebuild (rows change), and check each spring still holds its pair's value.
TYPED_TEST(Neighbors, HistoryIsKeyedByGlobalIds) {
  EngineSetup s = free_space(6.0, 5.0);
  s.check_every = 1000000;
  s.sort_every = 0;
  s.dt = 1e-6;
  HostParticles p = random_cloud(400, 6.0, 5.0, 4.0, 5);
  SoftSphereEngine<TypeParam, HookeHistory, false> engine(s, p, {});
  auto& list = engine.neighbor_list();
  auto& dev = engine.particles();
  fill_spring_keys(list, dev);
  const int before_pairs = int(list.count.extent(0));
  // Shift everything by a random small amount so that pairs enter and leave the list.
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), dev.x);
  std::mt19937 rng(9);
  std::normal_distribution<double> jitter(0, 0.05);
  for (int i = 0; i < dev.n; ++i) for (int d = 0; d < 3; ++d) x(i, d) += jitter(rng);
  Kokkos::deep_copy(dev.x, x);
  std::set<std::pair<std::int64_t, std::int64_t>> old_pairs;
  {
    auto nl = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.neigh);
    auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.count);
    for (int i = 0; i < p.n; ++i) for (int k = 0; k < cnt(i); ++k) old_pairs.insert({p.gid(i), p.gid(nl(i, k))});
  }
  list.build(dev, s.box);
  auto nl = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.neigh);
  auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.count);
  auto sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.shear);
  int kept = 0, fresh = 0;
  for (int i = 0; i < p.n; ++i)
    for (int k = 0; k < cnt(i); ++k) {
      const auto a = p.gid(i), b = p.gid(nl(i, k));
      if (old_pairs.count({a, b})) { EXPECT_EQ(sh(i, k, 0), double(a * 100003 + b)); ++kept; }
      else { EXPECT_EQ(sh(i, k, 0), 0.0); ++fresh; }
    }
  EXPECT_GT(before_pairs, 0);
  EXPECT_GT(kept, 100);
  EXPECT_GT(fresh, 10);
}

}  // namespace repose::test
