// The domain decomposition reproduces the one-process trajectory bit for bit: the paper's chute
// (20 x 10, N = 8000) run for 10^4 steps on 1, 2, 3 or 4 ranks ends with the same positions,
// velocities, spins and tangential springs, keyed by global id, as the plain engine (no MPI, no
// ghosts, periodic cells), which is the independent truth. The spheres start with random
// velocities of up to 1 sqrt(g d) per component, so they collide, slide, cross subdomain faces
// and the periodic edges within the run. A checkpoint written on one rank count continues on another.
#include <gtest/gtest.h>
#include <mpi.h>

#include <Kokkos_Core.hpp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <tuple>

#include "core/Checkpoint.hpp"
#include "core/ChuteScene.hpp"
#include "core/Engine.hpp"
#include "core/ExecutionSpaces.hpp"

namespace repose::test {

constexpr long steps = 10000;

int world_rank() { int r = 0; MPI_Comm_rank(MPI_COMM_WORLD, &r); return r; }
int world_size() { int s = 1; MPI_Comm_size(MPI_COMM_WORLD, &s); return s; }

// Held until Kokkos is finalised (main() clears them).
std::optional<Scene> the_scene;

const Scene& scene() {
  if (!the_scene) {
    ChuteSpec spec;  // the paper's scene
    spec.initial_speed = 1.0;
    spec.seed = 11;
    the_scene = build_chute(spec);
  }
  return *the_scene;
}

EngineSetup setup(MPI_Comm comm, std::array<int, 2> grid = {0, 0}) {
  EngineSetup s;
  s.box = scene().box;
  s.walls = scene().walls(s.params);
  // Twenty times the paper's gravity, so that within 10^4 steps the fill has fallen onto the base
  // and formed a dense pile with enduring contacts (the scene is not the physics under test here).
  s.gravity = {20.0, 24.0};
  s.parallel.comm = comm;
  s.parallel.grid = grid;
  return s;
}

// The bits of every particle's state and of every spring, keyed by global ids.
struct Bits {
  std::map<std::int64_t, std::array<double, 9>> particle;
  std::map<std::pair<std::int64_t, std::int64_t>, std::array<double, 3>> spring;
};

std::optional<Bits> the_reference;

Bits bits_of(const EngineState& s) {
  Bits b;
  const auto& p = s.particles;
  for (int i = 0; i < p.n; ++i)
    b.particle[p.gid(i)] = {p.x(i, 0), p.x(i, 1), p.x(i, 2), p.v(i, 0), p.v(i, 1), p.v(i, 2), p.omega(i, 0), p.omega(i, 1), p.omega(i, 2)};
  for (std::size_t e = 0; 2 * e < s.history_pairs.size(); ++e)
    b.spring[{s.history_pairs[2 * e], s.history_pairs[2 * e + 1]}] = {s.history_shear[3 * e], s.history_shear[3 * e + 1], s.history_shear[3 * e + 2]};
  return b;
}

// Empty when bitwise equal, else the first difference.
std::string difference(const Bits& a, const Bits& b) {
  if (a.particle.size() != b.particle.size()) return "particle counts differ";
  for (const auto& [gid, v] : a.particle) {
    const auto it = b.particle.find(gid);
    if (it == b.particle.end()) return "particle " + std::to_string(gid) + " is missing";
    if (std::memcmp(v.data(), it->second.data(), sizeof(v)) != 0)
      return "particle " + std::to_string(gid) + " differs (x " + std::to_string(v[0]) + " vs " + std::to_string(it->second[0]) + ")";
  }
  if (a.spring.size() != b.spring.size())
    return "spring counts differ: " + std::to_string(a.spring.size()) + " vs " + std::to_string(b.spring.size());
  for (const auto& [key, s] : a.spring) {
    const auto it = b.spring.find(key);
    if (it == b.spring.end() || std::memcmp(s.data(), it->second.data(), sizeof(s)) != 0)
      return "spring " + std::to_string(key.first) + "-" + std::to_string(key.second) + " differs or is missing";
  }
  return "";
}

// The truth: one process, no decomposition (computed on rank 0 only, once).
const Bits& reference() {
  if (!the_reference) {
    the_reference.emplace();
    if (world_rank() == 0) {
      auto e = make_engine<DefaultSpace>(setup(MPI_COMM_NULL), scene().particles);
      e->run(steps);
      *the_reference = bits_of(e->state());
    }
  }
  return *the_reference;
}

// Rank 0 compares; every rank gets the verdict.
void expect_reference(const EngineState& state, const std::string& what) {
  std::string diff = world_rank() == 0 ? difference(reference(), bits_of(state)) : "";
  int bad = !diff.empty();
  MPI_Bcast(&bad, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (world_rank() == 0) {
    EXPECT_TRUE(diff.empty()) << what << ": " << diff;
    if (diff.empty()) std::printf("%s: bitwise equal to one process (%zu particles, %zu springs)\n", what.c_str(),
                                  reference().particle.size(), reference().spring.size());
  } else {
    EXPECT_FALSE(bad) << what << " (see rank 0)";
  }
}

TEST(Decomposition, TheChuteIsBitwiseTheOneProcessTrajectory) {
  reference();
  auto e = make_engine<DefaultSpace>(setup(MPI_COMM_WORLD), scene().particles);
  e->run(steps);
  const EngineState s = e->state();
  if (world_rank() == 0) std::printf("%s\n", e->description().c_str());
  expect_reference(s, std::to_string(world_size()) + " ranks, automatic grid");
  // The flow really exercised the springs and moved particles across faces.
  if (world_rank() == 0) EXPECT_GT(reference().spring.size(), 1000u);
}

TEST(Decomposition, SlabsAlongYGiveTheSameBits) {
  auto e = make_engine<DefaultSpace>(setup(MPI_COMM_WORLD, {1, world_size()}), scene().particles);
  e->run(steps);
  expect_reference(e->state(), std::to_string(world_size()) + " ranks, grid 1 x " + std::to_string(world_size()));
}

// `split` steps of the run on `first`, a checkpoint file, the rest on `second` (each a
// communicator or MPI_COMM_NULL for the ranks not in it). as_scene: the rest starts from the state
// as a state scene does (scene.kind = "state"), which does not know the neighbour builds so far.
EngineState run_in_two_halves(MPI_Comm first, MPI_Comm second, const std::string& path, long split = steps / 2,
                              bool as_scene = false) {
  if (first != MPI_COMM_NULL) {
    auto e = make_engine<DefaultSpace>(setup(first), scene().particles);
    e->run(split);
    Checkpoint c;
    c.state = e->state();
    c.box = scene().box;
    int r = 0;
    MPI_Comm_rank(first, &r);
    if (r == 0) write_checkpoint(path, c);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  EngineState end;
  if (second != MPI_COMM_NULL) {
    Checkpoint c = read_checkpoint(path);
    if (as_scene) c.state.builds = 0;
    auto e = restore_engine<DefaultSpace>(setup(second), c.state);
    e->run(steps - split);
    end = e->state();
  }
  // Rank 0 is in both groups below, so it holds the end state.
  return end;
}

TEST(Decomposition, ACheckpointContinuesOnAnotherRankCount) {
  if (world_size() < 2) GTEST_SKIP() << "needs two ranks or more";
  MPI_Comm half = MPI_COMM_NULL;
  const bool in_half = world_rank() < world_size() / 2;
  MPI_Comm_split(MPI_COMM_WORLD, in_half ? 0 : MPI_UNDEFINED, world_rank(), &half);
  const std::string path = "decomposition_restart_np" + std::to_string(world_size()) + ".h5";
  const std::string all = std::to_string(world_size()) + " ranks", some = std::to_string(world_size() / 2) + " rank(s)";
  expect_reference(run_in_two_halves(MPI_COMM_WORLD, half, path), "written on " + all + ", continued on " + some);
  expect_reference(run_in_two_halves(half, MPI_COMM_WORLD, path), "written on " + some + ", continued on " + all);
  if (half != MPI_COMM_NULL) MPI_Comm_free(&half);
  if (world_rank() == 0) std::remove(path.c_str());
}

// A state with no count of neighbour builds (a state scene's) keeps every spring through its first
// rebuild, and on several ranks the particles that left a subdomain by then migrate (both were
// once decided from that count, which lost springs, and under MPI contacts, at the first rebuild).
// Split early, while the fill still falls fast, so that particles do cross faces by that rebuild.
TEST(Decomposition, AStateSceneContinuesLikeTheCheckpoint) {
  MPI_Comm self = world_rank() == 0 ? MPI_COMM_SELF : MPI_COMM_NULL;
  const std::string path = "decomposition_state_np" + std::to_string(world_size()) + ".h5";
  expect_reference(run_in_two_halves(self, MPI_COMM_WORLD, path, 300, true),
                   "written on one process, continued as a state scene on " + std::to_string(world_size()) + " rank(s)");
  if (world_rank() == 0) std::remove(path.c_str());
}

// The same, where it bites: the state's build positions shifted by -0.3 along x and y (the same
// list: every pair keeps its separation), so that at the restart a band of particles has crossed
// each periodic face since the last build (their build positions at the far end of the box, which
// another rank owns) and the first rebuild, at the first step, must migrate them; on R ranks as
// on one process, bit for bit.
TEST(Decomposition, AStateSceneWhoseParticlesCrossThePeriodicFaceMigrates) {
  auto first = make_engine<DefaultSpace>(setup(MPI_COMM_NULL), scene().particles);  // every rank, the same bits
  first->run(3000);  // a dense pile by then
  EngineState st = first->state();
  st.builds = 0;
  HostParticles& p = st.particles;
  const Box& box = scene().box;
  int crossed = 0;
  for (int i = 0; i < p.n; ++i) {
    bool inside = true;
    for (int d = 0; d < 2; ++d) inside = inside && p.x(i, d) >= box.lo[d] && p.x(i, d) < box.hi[d];
    if (!inside) continue;
    bool wraps = false;
    for (int d = 0; d < 3; ++d) {
      p.x_build(i, d) = p.x(i, d) - (d < 2 ? 0.3 : 0.0);
      if (d < 2 && p.x_build(i, d) < box.lo[d]) { p.x_build(i, d) += box.length(d); wraps = true; }
    }
    crossed += wraps;
  }
  ASSERT_GE(crossed, 5);
  std::string diff;
  auto e = restore_engine<DefaultSpace>(setup(MPI_COMM_WORLD), st);
  e->run(400);
  const Bits got = bits_of(e->state());
  if (world_rank() == 0) {
    auto one = restore_engine<DefaultSpace>(setup(MPI_COMM_NULL), st);
    one->run(400);
    diff = difference(bits_of(one->state()), got);
    EXPECT_TRUE(diff.empty()) << world_size() << " ranks: " << diff;
    EXPECT_GE(one->neighbor_builds(), 2);
  }
}

// Another instantiation: frictionless Hertz (no history rows to migrate) on a polydisperse chute
// (radii 0.35 to 0.65: the interaction range follows the largest sphere of the whole scene).
TEST(Decomposition, FrictionlessPolydisperseHertzIsBitwiseTheOneProcessTrajectory) {
  ChuteSpec spec;
  spec.lx = 12; spec.ly = 8; spec.n_flowing = 1500; spec.seed = 3;
  spec.radius_min = 0.35; spec.radius_max = 0.65; spec.initial_speed = 1.0;
  const Scene poly = build_chute(spec);
  auto setup_for = [&](MPI_Comm comm) {
    EngineSetup s = setup(comm);
    s.box = poly.box;
    s.normal_model = "hertz";
    s.friction = false;
    s.walls = poly.walls(s.params);
    return s;
  };
  auto e = make_engine<DefaultSpace>(setup_for(MPI_COMM_WORLD), poly.particles);
  e->run(4000);
  const Bits got = bits_of(e->state());
  std::string diff;
  if (world_rank() == 0) {
    auto one = make_engine<DefaultSpace>(setup_for(MPI_COMM_NULL), poly.particles);
    one->run(4000);
    diff = difference(bits_of(one->state()), got);
    EXPECT_TRUE(got.spring.empty());
  }
  int bad = !diff.empty();
  MPI_Bcast(&bad, 1, MPI_INT, 0, MPI_COMM_WORLD);
  EXPECT_FALSE(bad) << world_size() << " ranks, frictionless Hertz, polydisperse: " << diff;
}

// The scene's Views go before Kokkos is finalised.
class ReleaseScene : public ::testing::Environment {
 public:
  void TearDown() override { the_scene.reset(); }
};
[[maybe_unused]] const auto* const release_scene = ::testing::AddGlobalTestEnvironment(new ReleaseScene);

}  // namespace repose::test
