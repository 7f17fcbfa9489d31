// Speed against error for the contact model's two numerical knobs (issue 8): the time step at the
// paper's stiffness (dt = t_c/10 ... t_c/200) and the stiffness at a fixed t_c/dt = 50 (k_n = 2e4
// ... 2e7, gamma_n scaled with sqrt(k_n) so that the restitution stays 0.88). For every point:
// - cost: particle-steps per second of a small chute (8 x 5, 400 flowing spheres, the fill falling
//   onto the base at 24 degrees for 4 tau) and the wall time per simulated tau that gives;
// - errors against exact references: the restitution and contact time of a binary impact
//   against the closed forms (mean absolute error over 8 contact phases), the energy-ledger
//   residual of the chute per tau (|E(T) - E(0) + dissipated| / dissipated / T; exact: 0), and the
//   mean overlap of the chute's contacts at the end relative to the diameter (the rigid limit: 0);
// - the flow itself: the same chute goes on flowing at 24 degrees to 8 tau, then the bulk packing
//   fraction (centres in the slab 2 to 6 d above the base) and the velocity of the top of the
//   dense layer (mean v_x 6 to 7 d above the base) are averaged over 4 tau (20 samples, with their
//   standard errors); scripts/speed_error_report.py compares them with each sweep's converged
//   end (t_c/dt = 200; k_n = 2e7, the rigid limit). The default point is repeated on three other
//   random chutes (sweep "seed") to measure the realisation-to-realisation spread.
// Prints one line per point; scripts/speed_error_report.py turns them into the table and the
// Pareto plot of docs/performance.md.
//
//   bench_speed_error [--tau 4] [--flow-tau 4]
#include <Kokkos_Core.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/ChuteScene.hpp"
#include "core/Engine.hpp"
#include "core/ExecutionSpaces.hpp"
#include "physics/Restitution.hpp"
#include "ImpactErrors.hpp"

using namespace repose;

namespace {

struct Point {
  const char* sweep;
  double kn, gamma_n, dt;
  std::uint64_t seed = 2;  // of the chute's base and fill
};

// The mean overlap over contacts, brute force (the scene is small).
double mean_overlap(const HostParticles& p, const Box& box) {
  double sum = 0;
  int n = 0;
  for (int i = 0; i < p.n; ++i)
    for (int j = i + 1; j < p.n; ++j) {
      Vec3 d{p.x(i, 0) - p.x(j, 0), p.x(i, 1) - p.x(j, 1), p.x(i, 2) - p.x(j, 2)};
      box.minimum_image(d);
      const double gap = std::sqrt(norm2(d)) - p.radius(i) - p.radius(j);
      if (gap < 0 && !(p.flag(i) == Frozen && p.flag(j) == Frozen)) { sum -= gap; ++n; }
    }
  return n ? sum / n : 0.0;
}

struct MeanError {
  double mean = 0, error = 0;
};

MeanError mean_error(const std::vector<double>& x) {
  MeanError r;
  for (double v : x) r.mean += v / double(x.size());
  for (double v : x) r.error += (v - r.mean) * (v - r.mean);
  r.error = std::sqrt(r.error / double(x.size() - 1) / double(x.size()));
  return r;
}

// Bulk packing fraction and top-of-layer velocity, sampled `samples` times over `tau`.
std::pair<MeanError, MeanError> flow_measures(Engine& engine, const Scene& scene, double dt, double tau, int samples) {
  const double area = scene.box.length(0) * scene.box.length(1);
  std::vector<double> phi, top;
  for (int k = 0; k < samples; ++k) {
    engine.run(long(std::lround(tau / samples / dt)));
    const HostParticles p = engine.host_state();
    double in_slab = 0, vx = 0, n_top = 0;
    for (int i = 0; i < p.n; ++i) {
      if (p.flag(i) == Frozen) continue;
      const double h = p.x(i, 2) - scene.base_top;
      if (h >= 2 && h < 6) in_slab += 4.0 / 3.0 * M_PI * std::pow(p.radius(i), 3);
      if (h >= 6 && h < 7) { vx += p.v(i, 0); ++n_top; }
    }
    phi.push_back(in_slab / (4.0 * area));
    top.push_back(n_top > 0 ? vx / n_top : 0.0);
  }
  return {mean_error(phi), mean_error(top)};
}

}  // namespace

int main(int argc, char** argv) {
  double tau = 4.0, flow_tau = 4.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--tau") tau = std::atof(argv[i + 1]);
    if (std::string(argv[i]) == "--flow-tau") flow_tau = std::atof(argv[i + 1]);
  }
  Kokkos::ScopeGuard kokkos(argc, argv);
  const double kn0 = 2.0e5, gamma0 = 50.0, tc0 = hooke_contact_time(kn0, gamma0, 0.5);
  std::vector<Point> points;
  for (double ratio : {10.0, 25.0, 50.0, 100.0, 200.0}) points.push_back({"dt", kn0, gamma0, tc0 / ratio});
  for (double kn : {2.0e4, 2.0e5, 2.0e6, 2.0e7}) {
    const double g = gamma0 * std::sqrt(kn / kn0);
    points.push_back({"kn", kn, g, hooke_contact_time(kn, g, 0.5) / 50.0});
  }
  // The default point on other chutes (other random bases and fills): how much the flow measures
  // vary from one realisation to the next.
  for (std::uint64_t seed : {3, 4, 5}) points.push_back({"seed", kn0, gamma0, tc0 / 50.0, seed});
  std::printf("# sweep kn gamma_n dt tc_over_dt p_steps_per_s wall_s_per_tau e_error tc_error ledger_per_tau mean_overlap phi_bulk phi_se v_top v_top_se\n");
  for (const Point& pt : points) {
    ChuteSpec spec;
    spec.lx = 8; spec.ly = 5; spec.n_flowing = 400; spec.seed = pt.seed;
    const Scene scene = build_chute(spec);
    double e_err = 0, tc_err = 0;
    impact_errors(pt.kn, pt.gamma_n, pt.dt, e_err, tc_err);
    EngineSetup s;
    s.box = scene.box;
    s.params.kn = pt.kn;
    s.params.kt = 2.0 / 7.0 * pt.kn;
    s.params.gamma_n = pt.gamma_n;
    s.params.gamma_t = 0.5 * pt.gamma_n;
    s.walls = scene.walls(s.params);
    s.dt = pt.dt;
    auto engine = make_engine<DefaultSpace>(s, scene.particles, [](const std::string&) {});
    const Thermo t0 = engine->thermo();
    const long steps = long(std::lround(tau / pt.dt));
    const auto start = std::chrono::steady_clock::now();
    engine->run(steps);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const Thermo t1 = engine->thermo();
    const double dissipated = (t1.diss_normal + t1.diss_tangential + t1.diss_sliding) - (t0.diss_normal + t0.diss_tangential + t0.diss_sliding);
    const double ledger = dissipated > 0 ? std::fabs(t1.total() - t0.total()) / dissipated / tau : 0.0;
    const double rate = t1.n_flowing * double(steps) / wall;
    const double overlap = mean_overlap(engine->host_state(), scene.box);
    engine->run(long(std::lround(flow_tau / pt.dt)));
    const auto [phi, top] = flow_measures(*engine, scene, pt.dt, flow_tau, 20);
    std::printf("%s %.3e %.4g %.4e %.1f %.4e %.4e %.3e %.3e %.3e %.3e %.5f %.5f %.5f %.5f\n", pt.sweep, pt.kn, pt.gamma_n,
                pt.dt, hooke_contact_time(pt.kn, pt.gamma_n, 0.5) / pt.dt, rate, wall / tau, e_err, tc_err, ledger, overlap,
                phi.mean, phi.error, top.mean, top.error);
    std::fflush(stdout);
  }
  return 0;
}
