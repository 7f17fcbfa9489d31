// Strong scaling of the domain decomposition: the chute at N flowing spheres run on however many
// ranks mpirun gives, timed over the step loop. Prints one line per run: ranks, threads per rank,
// grid, particle-steps per second (flowing particles x steps / wall time), the fraction of the wall
// time in halo exchange and migration (largest over ranks), ghosts per rank and the halo bytes
// sent per step. `--plain` (one rank) runs the engine without a decomposition, for comparison.
// The measured state is a dense flowing pile: `--settle S --state FILE` makes it once (the fill
// falls for S steps under 20 g at 24 degrees, so that it collapses quickly, and is saved as a
// checkpoint); later runs with `--state FILE` start from it. Then `--warmup` steps at g = 1 and the
// timed `--steps`. scripts/bench_scaling.sh runs the table of docs/scaling.md. `--tile KX KY`
// repeats the saved state KX x KY times in x and y (core/SceneEdits.hpp).
//
//   mpirun -np R bench_scaling [--n 32000] [--steps 1000] [--warmup 1000] [--plain] [--settle S] [--state FILE]
//                              [--tile KX KY] [--skin 0.1]
#include <mpi.h>

#include <Kokkos_Core.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "core/Checkpoint.hpp"
#include "core/ChuteScene.hpp"
#include "core/ExecutionSpaces.hpp"
#include "core/SoftSphereEngine.hpp"
#include "PaperChute.hpp"
#include "core/SceneEdits.hpp"

using namespace repose;

namespace {

struct Args {
  int n = 32000;
  long steps = 1000, warmup = 1000;
  long settle = 0;
  bool plain = false;
  std::string state;
  int tile[2] = {1, 1};
  double skin = 0.1;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--plain") { a.plain = true; continue; }
    if (k == "--tile" && i + 2 < argc) { a.tile[0] = std::stoi(argv[i + 1]); a.tile[1] = std::stoi(argv[i + 2]); i += 2; continue; }
    if (i + 1 >= argc) { std::fprintf(stderr, "bench_scaling: %s needs a value\n", k.c_str()); std::exit(2); }
    const std::string v = argv[++i];
    if (k == "--n") a.n = std::stoi(v);
    else if (k == "--steps") a.steps = std::stol(v);
    else if (k == "--warmup") a.warmup = std::stol(v);
    else if (k == "--settle") a.settle = std::stol(v);
    else if (k == "--state") a.state = v;
    else if (k == "--skin") a.skin = std::stod(v);
    else { std::fprintf(stderr, "bench_scaling: unknown option %s\n", k.c_str()); std::exit(2); }
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const Args a = parse(argc, argv);
  {
    Kokkos::ScopeGuard kokkos(argc, argv);
    const Scene scene = build_chute(bench::paper_chute(a.n));
    EngineSetup s;
    s.box = scene.box;
    s.walls = scene.walls(s.params);
    if (!a.plain) s.parallel.comm = MPI_COMM_WORLD;
    s.skin = a.skin;
    using Chute = SoftSphereEngine<DefaultSpace, HookeHistory, true>;
    if (a.settle > 0) {
      EngineSetup heavy = s;
      heavy.gravity.g = 20.0;
      Chute settling(heavy, scene.particles, {});
      settling.run(a.settle);
      Checkpoint c;
      c.state = settling.state();
      c.box = scene.box;
      if (rank == 0) write_checkpoint(a.state, c);
      MPI_Barrier(MPI_COMM_WORLD);
    }
    std::unique_ptr<Chute> start;
    if (a.state.empty()) start = std::make_unique<Chute>(s, scene.particles, nullptr);
    else if (a.tile[0] * a.tile[1] > 1) start = std::make_unique<Chute>(s, tiled(read_checkpoint(a.state).state.particles, s.box, a.tile[0], a.tile[1]), nullptr);
    else start = std::make_unique<Chute>(s, read_checkpoint(a.state).state, nullptr);
    Chute& engine = *start;
    engine.run(a.warmup);
    const double comm0 = engine.communication_seconds();
    MPI_Barrier(MPI_COMM_WORLD);
    const auto t0 = std::chrono::steady_clock::now();
    engine.run(a.steps);
    Kokkos::fence();
    MPI_Barrier(MPI_COMM_WORLD);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double comm = engine.communication_seconds() - comm0, ghosts = engine.particles().n_ghost;
    MPI_Allreduce(MPI_IN_PLACE, &comm, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, &ghosts, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    const auto& t = engine.thermo();
    const Decomposition* dd = engine.decomposition();
    const std::string g = dd ? std::to_string(dd->dims[0]) + "x" + std::to_string(dd->dims[1]) : "plain";
    if (rank == 0)
      std::printf("N %7d  ranks %d  threads %2d  grid %-5s  %.3e p-steps/s  comm %5.1f%%  ghosts/rank %8.0f  halo %.2f MB/step"
                  "  z %.2f\n",
                  t.n_flowing, size, int(DefaultSpace().concurrency()), g.c_str(), t.n_flowing * double(a.steps) / wall,
                  100.0 * comm / wall, ghosts / size, ghosts * 9 * 8 / 1e6, t.z_all);
  }
  MPI_Finalize();
  return 0;
}
