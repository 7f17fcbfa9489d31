// Scene edits: a flowing chute replicated 2 x 3 over its periodic plane, springs carried, evolves
// copy for copy as the original does (a periodic system cannot tell its copies apart), which
// fails if any spring is lost, joins the wrong copies or keeps the wrong orientation; velocity noise touches only the flowing
// spheres, within its bounds, reproducibly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "Backends.hpp"
#include "core/ChuteScene.hpp"
#include "core/Engine.hpp"
#include "core/SceneEdits.hpp"

namespace repose::test {

template <class Space>
class SceneEdits : public ::testing::Test {};
TYPED_TEST_SUITE(SceneEdits, Backends, BackendName);

// A small chute after 4 tau of flow at 24 deg, as a scene carrying the engine's springs.
template <class Space>
Scene flowing_chute(EngineSetup& setup) {
  ChuteSpec spec;
  spec.lx = 8; spec.ly = 5; spec.n_flowing = 300; spec.seed = 4;
  Scene s = build_chute(spec);
  setup.box = s.box;
  setup.walls = s.walls(setup.params);
  setup.gravity = {1.0, 24.0};
  auto engine = make_engine<Space>(setup, s.particles);
  engine->run(40000);
  const EngineState st = engine->state();
  s.particles = st.particles;
  s.history_pairs = st.history_pairs;
  s.history_shear = st.history_shear;
  s.wall_shear = st.wall_shear;
  return s;
}

// Largest |x - x_original - shift| over every copy of every particle, after `steps`.
template <class Space>
double copy_mismatch(const EngineSetup& setup, const Scene& original, const Scene& copies, long steps) {
  EngineSetup big = setup;
  big.box = copies.box;
  auto a = restore_engine<Space>(setup, start_state(original, 0));
  auto b = restore_engine<Space>(big, start_state(copies, 0));
  a->run(steps);
  b->run(steps);
  const HostParticles pa = a->host_state(), pb = b->host_state();
  std::int64_t stride = 0;
  for (int i = 0; i < pa.n; ++i) stride = std::max(stride, pa.gid(i) + 1);
  std::vector<int> row(stride);
  for (int i = 0; i < pa.n; ++i) row[pa.gid(i)] = i;
  const double lx = original.box.length(0), ly = original.box.length(1);
  double worst = 0;
  for (int k = 0; k < pb.n; ++k) {
    const int i = row[pb.gid(k) % stride];
    const std::int64_t copy = pb.gid(k) / stride;
    const int cx = int(copy / 3), cy = int(copy % 3);  // gid = g + (cx ky + cy) stride, ky = 3
    const double ux = pb.x(k, 0) + pb.image(k, 0) * copies.box.length(0) - cx * lx;
    const double uy = pb.x(k, 1) + pb.image(k, 1) * copies.box.length(1) - cy * ly;
    const double ox = pa.x(i, 0) + pa.image(i, 0) * lx, oy = pa.x(i, 1) + pa.image(i, 1) * ly;
    // The copies of one particle may sit in other periodic images of the small box.
    const double dx = std::remainder(ux - ox, lx), dy = std::remainder(uy - oy, ly);
    const double w = std::max({std::fabs(dx), std::fabs(dy), std::fabs(pb.x(k, 2) - pa.x(i, 2))});
    worst = std::max(worst, w);
  }
  return worst;
}

TYPED_TEST(SceneEdits, ReplicatedChuteEvolvesCopyForCopy) {
  EngineSetup setup;
  const Scene original = flowing_chute<TypeParam>(setup);
  ASSERT_GT(original.history_pairs.size() / 2, 100u) << "the test needs tangential springs";
  Scene copies = original;
  replicate(copies, 2, 3);
  ASSERT_EQ(copies.particles.n, 6 * original.particles.n);
  EXPECT_EQ(copies.n_base, 6 * original.n_base);
  EXPECT_EQ(copies.history_pairs.size(), 6 * original.history_pairs.size());
  EXPECT_DOUBLE_EQ(copies.box.length(0), 2 * original.box.length(0));
  EXPECT_DOUBLE_EQ(copies.box.length(1), 3 * original.box.length(1));
  std::set<std::int64_t> gids;
  for (int i = 0; i < copies.particles.n; ++i) gids.insert(copies.particles.gid(i));
  EXPECT_EQ(int(gids.size()), copies.particles.n);
  // 1000 steps (0.1 tau, neighbour rebuilds): only round-off separates the copies (it grows
  // tenfold every ~200 steps in this dense flow: chaos parts them within about a tau).
  const double with_springs = copy_mismatch<TypeParam>(setup, original, copies, 1000);
  EXPECT_LT(with_springs, 1e-9);
  // The same copies with their springs dropped part measurably: the bound above can fail.
  Scene unsprung = copies;
  std::fill(unsprung.history_shear.begin(), unsprung.history_shear.end(), 0.0);
  EXPECT_GT(copy_mismatch<TypeParam>(setup, original, unsprung, 1000), 1e3 * std::max(with_springs, 1e-12));
}

TEST(VelocityNoise, FlowingOnlyBoundedReproducible) {
  ChuteSpec spec;
  spec.lx = 6; spec.ly = 4; spec.n_flowing = 200;
  const Scene s = build_chute(spec);
  HostParticles a(s.particles.n), b(s.particles.n);
  Kokkos::deep_copy(a.v, s.particles.v);
  Kokkos::deep_copy(b.v, s.particles.v);
  for (int i = 0; i < s.particles.n; ++i) a.flag(i) = b.flag(i) = s.particles.flag(i);
  add_velocity_noise(a, 0.01, 7);
  add_velocity_noise(b, 0.01, 7);
  double largest = 0, sum = 0;
  int changed = 0;
  for (int i = 0; i < a.n; ++i)
    for (int d = 0; d < 3; ++d) {
      const double dv = a.v(i, d) - s.particles.v(i, d);
      EXPECT_EQ(a.v(i, d), b.v(i, d));
      if (s.particles.flag(i) == Frozen) EXPECT_EQ(dv, 0.0);
      else { largest = std::max(largest, std::fabs(dv)); sum += dv; changed += dv != 0; }
    }
  EXPECT_LE(largest, 0.01);
  EXPECT_GT(largest, 0.009);  // uniform on [-0.01, 0.01]: 600 draws reach near the bound
  EXPECT_EQ(changed, 3 * spec.n_flowing);
  EXPECT_LT(std::fabs(sum / changed), 4 * 0.01 / std::sqrt(3.0 * changed));
}

}  // namespace repose::test
