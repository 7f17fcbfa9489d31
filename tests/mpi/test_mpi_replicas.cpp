// Every rank runs the same small chute from the same seed; the trajectory must be bitwise the same
// on every rank (no rank-, time- or address-dependent state anywhere in scene building or stepping).
// Run under mpirun with 1, 2 and 4 ranks; it is also the harness the domain decomposition's tests use.
#include <gtest/gtest.h>
#include <mpi.h>

#include <Kokkos_Core.hpp>
#include <cstdint>
#include <cstring>

#include "core/ChuteScene.hpp"
#include "core/Engine.hpp"
#include "core/ExecutionSpaces.hpp"

namespace repose::test {

// FNV-1a over the bits of the positions, velocities and spins.
std::uint64_t state_hash(const HostParticles& p) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&](double v) {
    unsigned char b[8];
    std::memcpy(b, &v, 8);
    for (unsigned char c : b) h = (h ^ c) * 1099511628211ULL;
  };
  for (int i = 0; i < p.n; ++i)
    for (int d = 0; d < 3; ++d) { mix(p.x(i, d)); mix(p.v(i, d)); mix(p.omega(i, d)); }
  return h;
}

TEST(MpiReplicas, EveryRankComputesTheSameBits) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ChuteSpec spec;
  spec.lx = 8; spec.ly = 5; spec.n_flowing = 200; spec.seed = 5;
  const Scene scene = build_chute(spec);
  EngineSetup s;
  s.box = scene.box;
  s.walls = scene.walls(s.params);
  auto engine = make_engine<DefaultSpace>(s, scene.particles);
  engine->run(2000);
  const std::uint64_t mine = state_hash(engine->host_state());
  std::uint64_t lo = 0, hi = 0;
  MPI_Allreduce(&mine, &lo, 1, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&mine, &hi, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
  EXPECT_EQ(lo, hi) << "ranks disagree (" << size << " ranks)";
  EXPECT_GT(engine->thermo().ke_trans, 0.0);
}

}  // namespace repose::test
