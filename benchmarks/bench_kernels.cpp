// Google Benchmark kernels on the paper's chute (8000 flowing spheres after 1 tau of flow):
// neighbour build, contact forces, velocity Verlet, and one whole step, on every host backend.
#include <benchmark/benchmark.h>

#include <Kokkos_Core.hpp>
#include <memory>

#include "core/ChuteScene.hpp"
#include "core/SoftSphereEngine.hpp"

using namespace repose;

namespace {

struct ChuteState {
  EngineSetup setup;
  HostParticles particles;
  int n_flowing = 0;
};

// Made once and never destroyed: its views must not outlive Kokkos (finalized before statics die).
const ChuteState& chute() {
  static const ChuteState* state = new ChuteState([] {
    ChuteState c;
    ChuteSpec spec;
    const Scene scene = build_chute(spec);
    c.setup.box = scene.box;
    c.setup.walls = scene.walls(c.setup.params);
    c.setup.gravity = {1.0, 24.0};
    auto pre = make_engine<Kokkos::DefaultExecutionSpace>(c.setup, scene.particles);
    pre->run(10000);
    c.particles = pre->host_state();
    c.n_flowing = spec.n_flowing;
    return c;
  }());
  return *state;
}

template <class Space>
using ChuteEngine = SoftSphereEngine<Space, HookeHistory, true>;

template <class Space>
void BM_NeighborBuild(benchmark::State& st) {
  ChuteEngine<Space> e(chute().setup, chute().particles, {});
  for (auto _ : st) { e.neighbor_list().build(e.particles(), chute().setup.box); Kokkos::fence(); }
  st.counters["particles/s"] = benchmark::Counter(double(chute().particles.n), benchmark::Counter::kIsIterationInvariantRate);
}

template <class Space>
void BM_ContactForces(benchmark::State& st) {
  ChuteEngine<Space> e(chute().setup, chute().particles, {});
  const auto& s = chute().setup;
  WallSet walls;
  walls.count = 1;
  walls.wall[0] = s.walls[0];
  ContactKernel<Space, HookeHistory, true> k{e.particles(), e.neighbor_list(), e.stats(), s.params, walls, s.box,
                                              s.gravity.vector(), s.dt, 0.0, true};
  for (auto _ : st) { k.run(); Kokkos::fence(); }
  st.counters["particles/s"] = benchmark::Counter(double(chute().n_flowing), benchmark::Counter::kIsIterationInvariantRate);
}

template <class Space>
void BM_Integrate(benchmark::State& st) {
  ChuteEngine<Space> e(chute().setup, chute().particles, {});
  VelocityVerlet<Space, true> vv{e.particles(), 0.0};  // dt = 0: the state does not drift away
  for (auto _ : st) { vv.initial(); vv.final(); Kokkos::fence(); }
  st.counters["particles/s"] = benchmark::Counter(double(chute().n_flowing), benchmark::Counter::kIsIterationInvariantRate);
}

template <class Space>
void BM_WholeStep(benchmark::State& st) {
  ChuteEngine<Space> e(chute().setup, chute().particles, {});
  for (auto _ : st) { e.run(10); Kokkos::fence(); }
  st.counters["particle-steps/s"] = benchmark::Counter(10.0 * chute().n_flowing, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

#ifdef KOKKOS_ENABLE_SERIAL
BENCHMARK_TEMPLATE(BM_NeighborBuild, Kokkos::Serial)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ContactForces, Kokkos::Serial)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_Integrate, Kokkos::Serial)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_WholeStep, Kokkos::Serial)->Unit(benchmark::kMillisecond);
#endif
#ifdef KOKKOS_ENABLE_OPENMP
BENCHMARK_TEMPLATE(BM_NeighborBuild, Kokkos::OpenMP)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ContactForces, Kokkos::OpenMP)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_Integrate, Kokkos::OpenMP)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_WholeStep, Kokkos::OpenMP)->Unit(benchmark::kMillisecond);
#endif

int main(int argc, char** argv) {
  Kokkos::ScopeGuard kokkos(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
