// The cost of the in-situ analysis stage on the paper's chute: the same steps with every
// observer on at the default intervals and with none, on the default execution space. Prints the
// step-loop rates, the analysis time per observer as a fraction of the step loop, and the memory
// the correlators use per flowing particle.
//
//   bench_analysis [--n 8000] [--steps 10000] [--prerun 60000]
#include <Kokkos_Core.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "analysis/Analysis.hpp"
#include "core/ChuteScene.hpp"
#include "core/ExecutionSpaces.hpp"

using namespace repose;

namespace {

struct Result { double seconds = 0; std::unique_ptr<AnalysisStage> stage; };

// The driver's loop (core/Simulation.cpp): run to the next sample, record the contacts, sample.
Result run(const EngineSetup& s, const HostParticles& p, long steps, const AnalysisSpec& spec) {
  auto engine = make_engine<DefaultSpace>(s, p);
  Result r;
  r.stage = make_analysis<DefaultSpace>(spec, *engine);
  Kokkos::fence();
  const auto t0 = std::chrono::steady_clock::now();
  for (long done = 0; done < steps;) {
    const long next = std::min(steps, r.stage->next_sample(done));
    const bool sampling = next == r.stage->next_sample(done);
    engine->run(next - done, sampling);
    done = next;
    if (sampling) r.stage->sample(*engine);
  }
  Kokkos::fence();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  Kokkos::ScopeGuard kokkos(argc, argv);
  int n = 8000;
  long steps = 10000, prerun = 60000;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--n") n = std::atoi(argv[i + 1]);
    else if (k == "--steps") steps = std::atol(argv[i + 1]);
    else if (k == "--prerun") prerun = std::atol(argv[i + 1]);
    else { std::fprintf(stderr, "bench_analysis: unknown option %s\n", argv[i]); return 2; }
  }
  ChuteSpec spec;
  spec.n_flowing = n;
  spec.fill_spacing = 1.02;
  Scene scene = build_chute(spec);
  EngineSetup s;
  s.box = scene.box;
  s.walls = scene.walls(s.params);
  s.gravity = {1.0, 0.0};
  {
    auto pre = make_engine<DefaultSpace>(s, scene.particles);
    pre->run(prerun);
    scene.particles = pre->host_state();
    const Thermo t = pre->thermo();
    std::printf("# chute %g x %g, %d flowing; after %ld settling steps z = %.2f; %ld steps measured at 24 deg on %s\n",
                spec.lx, spec.ly, n, prerun, t.z_all, steps, DefaultSpace::name());
  }
  s.gravity = {1.0, 24.0};
  AnalysisSpec off;
  off.enabled = false;
  const AnalysisSpec on;  // every observer at its default interval
  const Result base = run(s, scene.particles, steps, off);
  const Result with = run(s, scene.particles, steps, on);
  double analysis = 0;
  for (const auto& [name, sec] : with.stage->timings()) analysis += sec;
  std::printf("step loop without analysis: %.3f s (%.3e particle-steps/s)\n", base.seconds, double(n) * steps / base.seconds);
  std::printf("step loop with analysis:    %.3f s (%.3e particle-steps/s), +%.1f%%\n", with.seconds,
              double(n) * steps / with.seconds, 100.0 * (with.seconds / base.seconds - 1));
  for (const auto& [name, sec] : with.stage->timings())
    std::printf("  %-18s %.3f s = %.2f%% of the step loop\n", name.c_str(), sec, 100.0 * sec / base.seconds);
  std::printf("  %-18s %.3f s = %.2f%% of the step loop\n", "all observers", analysis, 100.0 * analysis / base.seconds);
  std::printf("%s (F(t) projected to its full store from the mean contact list of %ld steps)\n",
              memory_line(with.stage->memory()).c_str(), steps);
  return 0;
}
