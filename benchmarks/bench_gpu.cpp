// The GPU check of docs/performance.md (scripts/gpu_check.sh builds and runs it on a GPU machine;
// it builds and runs anywhere, the default execution space standing in for the GPU).
//  1. Agreement: the paper's chute with N = --check-n flowing spheres settled into a dense pile
//     (the fill falls --settle steps under 20 g), then run at 24 deg on the default execution
//     space and on the host space from that same state: positions after --check-steps steps
//     (round-off apart: the two differ only in FMA contraction and reduction order) and the
//     thermo statistics after --stat-steps steps (chaos apart: within a few percent). Exits 1
//     when either fails.
//  2. Speed: the chute with N = --n flowing spheres settled the same way, then that pile tiled
//     over the periodic plane for each
//     factor of --tiles (N x 1, 10, 100 by default: 10^5, 10^6, 10^7), --warmup and --steps
//     steps timed: particle-steps per second, full contact history, double precision.
//
//   bench_gpu [--check-n 8000] [--check-steps 100] [--stat-steps 2000] [--n 100000] [--settle 10000]
//             [--tiles 1 10 100] [--warmup 100] [--steps 500]
#include <Kokkos_Core.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "PaperChute.hpp"
#include "core/SceneEdits.hpp"
#include "core/ChuteScene.hpp"
#include "core/SoftSphereEngine.hpp"

using namespace repose;

namespace {

struct Args {
  int check_n = 8000, n = 100000;
  long check_steps = 100, stat_steps = 2000, settle = 10000, warmup = 100, steps = 500;
  std::vector<int> tiles = {1, 10, 100};
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) { std::fprintf(stderr, "bench_gpu: %s needs a value\n", k.c_str()); std::exit(2); }
      return argv[++i];
    };
    if (k == "--check-n") a.check_n = std::stoi(value());
    else if (k == "--check-steps") a.check_steps = std::stol(value());
    else if (k == "--stat-steps") a.stat_steps = std::stol(value());
    else if (k == "--n") a.n = std::stoi(value());
    else if (k == "--settle") a.settle = std::stol(value());
    else if (k == "--warmup") a.warmup = std::stol(value());
    else if (k == "--steps") a.steps = std::stol(value());
    else if (k == "--tiles") {
      a.tiles.clear();
      while (i + 1 < argc && argv[i + 1][0] != '-') a.tiles.push_back(std::stoi(argv[++i]));
    } else { std::fprintf(stderr, "bench_gpu: unknown option %s\n", k.c_str()); std::exit(2); }
  }
  return a;
}

using Device = Kokkos::DefaultExecutionSpace;
using Host = Kokkos::DefaultHostExecutionSpace;
template <class Space> using Chute = SoftSphereEngine<Space, HookeHistory, true>;

EngineSetup setup_for(const Scene& scene) {
  EngineSetup s;
  s.box = scene.box;
  s.walls = scene.walls(s.params);
  s.gravity = {1.0, 24.0};
  return s;
}

template <class Space>
HostParticles run_on(const EngineSetup& s, const HostParticles& start, long steps, Thermo* thermo) {
  Chute<Space> engine(s, start, {});
  engine.run(steps);
  if (thermo) *thermo = engine.thermo();
  return engine.host_state();
}

double max_difference(const HostParticles& a, const HostParticles& b) {
  double worst = 0;
  for (int i = 0; i < a.n; ++i)
    for (int d = 0; d < 3; ++d) worst = std::fmax(worst, std::fabs(a.x(i, d) - b.x(i, d)));
  return worst;
}

// The fill of N spheres settled into a dense pile: `settle` steps falling under 20 g.
HostParticles settled(const Scene& scene, const EngineSetup& s, long settle) {
  EngineSetup heavy = s;
  heavy.gravity.g = 20.0;
  return run_on<Device>(heavy, scene.particles, settle, nullptr);
}

bool agreement(const Args& a) {
  const Scene scene = build_chute(bench::paper_chute(a.check_n));
  const EngineSetup s = setup_for(scene);
  const HostParticles pile = settled(scene, s, a.settle);
  const double dx = max_difference(run_on<Device>(s, pile, a.check_steps, nullptr), run_on<Host>(s, pile, a.check_steps, nullptr));
  Thermo td, th;
  run_on<Device>(s, pile, a.stat_steps, &td);
  run_on<Host>(s, pile, a.stat_steps, &th);
  const double n = td.n_flowing;
  auto rel = [](double x, double y) { return std::fabs(x - y) / std::fmax(std::fabs(y), 1e-300); };
  const double dke = rel(td.ke_trans, th.ke_trans), dz = rel(td.z_flowing, th.z_flowing),
               dpe = rel(td.pe_grav, th.pe_grav);
  const bool ok = dx < 1e-6 && dke < 0.05 && dz < 0.05 && dpe < 1e-3;
  std::printf("agreement %s vs %s, N = %d: max|dx| after %ld steps %.2e (limit 1e-6); after %ld steps KE/N %.5g vs %.5g "
              "(%.2f%%), z %.4g vs %.4g (%.2f%%), PE/N %.6g vs %.6g (%.4f%%; limits 5%%, 5%%, 0.1%%): %s\n",
              Device::name(), Host::name(), a.check_n, a.check_steps, dx, a.stat_steps, td.ke_trans / n, th.ke_trans / n,
              100 * dke, td.z_flowing, th.z_flowing, 100 * dz, td.pe_grav / n, th.pe_grav / n, 100 * dpe, ok ? "PASS" : "FAIL");
  return ok;
}

void speed(const Args& a) {
  const Scene scene = build_chute(bench::paper_chute(a.n));
  const EngineSetup s = setup_for(scene);
  const HostParticles pile = settled(scene, s, a.settle);
  for (int tile : a.tiles) {
    // Tile factor k as kx x ky with kx / ky as close to 1 as its factors allow (the pile's 2:1 box keeps its shape).
    int kx = tile, ky = 1;
    for (int f = 1; f * f <= tile; ++f)
      if (tile % f == 0 && std::abs(double(tile / f) / f - 1.0) <= std::abs(double(kx) / ky - 1.0)) { kx = tile / f; ky = f; }
    EngineSetup t = s;
    const HostParticles start = tiled(pile, t.box, kx, ky);
    Chute<Device> engine(t, start, {});
    engine.run(a.warmup);
    Kokkos::fence();
    const auto t0 = std::chrono::steady_clock::now();
    engine.run(a.steps);
    Kokkos::fence();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Thermo th = engine.thermo();
    std::printf("speed %s: N %9d (pile x %d x %d)  %.3e particle-steps/s  %.3f ms/step  z %.2f\n", Device::name(),
                th.n_flowing, kx, ky, th.n_flowing * double(a.steps) / wall, 1e3 * wall / a.steps, th.z_flowing);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Kokkos::ScopeGuard kokkos(argc, argv);
  const Args a = parse(argc, argv);
  const bool ok = agreement(a);
  std::fflush(stdout);
  speed(a);
  return ok ? 0 : 1;
}
