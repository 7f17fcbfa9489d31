// Speed against error for the contact model's two numerical knobs (issue 8): the time step at the
// paper's stiffness (dt = t_c/10 ... t_c/200) and the stiffness at a fixed t_c/dt = 50 (k_n = 2e4
// ... 2e7, gamma_n scaled with sqrt(k_n) so that the restitution stays 0.88). For every point:
// - cost: particle-steps per second of a small chute (8 x 5, 400 flowing spheres; the fill falls
//   onto the base at 24 degrees for 4 tau, flows on for 4, and is sampled over 4 more) and the
//   wall time per simulated tau that gives, for Repose and for LAMMPS (2 MPI ranks, the same
//   protocol from the same fill: its rows "lammps-dt", "lammps-kn");
// - errors against exact references: the restitution and contact time of a binary impact
//   against the closed forms (mean absolute error over 8 contact phases), the energy-ledger
//   residual of the chute per tau over the first 4 tau (|E(T) - E(0) + dissipated| / dissipated / T;
//   exact: 0; Repose only), and the mean overlap of the chute's contacts at 4 tau relative to the
//   diameter (the rigid limit: 0);
// - the flow itself: after 8 tau, the bulk packing
//   fraction (centres in the slab 2 to 6 d above the base) and the velocity of the top of the
//   dense layer (mean v_x 6 to 7 d above the base) are averaged over 4 tau (20 samples, with their
//   standard errors); scripts/speed_error_report.py compares them with each sweep's converged
//   end (t_c/dt = 200; k_n = 2e7, the rigid limit). The default point is repeated on three other
//   random chutes (sweep "seed") to measure the realisation-to-realisation spread.
// Prints one line per point; scripts/speed_error_report.py turns them into the table and the
// Pareto plot of docs/performance.md.
//
//   bench_speed_error [--tau 4] [--lammps lmp] [--input chute.in] [--dir /tmp]   (--lammps "": no LAMMPS)
#include <Kokkos_Core.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "core/ChuteScene.hpp"
#include "core/Engine.hpp"
#include "core/ExecutionSpaces.hpp"
#include "physics/Restitution.hpp"
#include "ImpactErrors.hpp"
#include "LammpsPeer.hpp"
#include "core/LammpsData.hpp"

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

// Bulk packing fraction (spheres 2 to 6 d above the base) and top-of-layer velocity (mean v_x
// 6 to 7 d above it) of one configuration.
std::pair<double, double> flow_sample(const HostParticles& p, const Scene& scene) {
  const double area = scene.box.length(0) * scene.box.length(1);
  double in_slab = 0, vx = 0, n_top = 0;
  for (int i = 0; i < p.n; ++i) {
    if (p.flag(i) == Frozen) continue;
    const double h = p.x(i, 2) - scene.base_top;
    if (h >= 2 && h < 6) in_slab += 4.0 / 3.0 * M_PI * std::pow(p.radius(i), 3);
    if (h >= 6 && h < 7) { vx += p.v(i, 0); ++n_top; }
  }
  return {in_slab / (4.0 * area), n_top > 0 ? vx / n_top : 0.0};
}

// One code's run of a point: three phases of `every` x 20 steps (about tau each): the fill falls
// onto the base, the layer flows on, and the flow is sampled every `every` steps.
struct Outcome {
  double rate = 0, ledger = NAN, overlap = 0;  // ledger: Repose only
  MeanError phi, top;
};
constexpr int samples = 20;

Outcome run_repose(const EngineSetup& s, const Scene& scene, long every) {
  auto engine = make_engine<DefaultSpace>(s, scene.particles, [](const std::string&) {});
  Outcome r;
  const Thermo t0 = engine->thermo();
  const auto start = std::chrono::steady_clock::now();
  engine->run(samples * every);
  const Thermo t1 = engine->thermo();
  const double dissipated = (t1.diss_normal + t1.diss_tangential + t1.diss_sliding) - (t0.diss_normal + t0.diss_tangential + t0.diss_sliding);
  r.ledger = dissipated > 0 ? std::fabs(t1.total() - t0.total()) / dissipated / (samples * every * s.dt) : 0.0;
  r.overlap = mean_overlap(engine->host_state(), scene.box);
  engine->run(samples * every);
  std::vector<double> phi, top;
  for (int k = 0; k < samples; ++k) {
    engine->run(every);
    const auto [f, v] = flow_sample(engine->host_state(), scene);
    phi.push_back(f);
    top.push_back(v);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.rate = t1.n_flowing * 3.0 * samples * every / wall;
  r.phi = mean_error(phi);
  r.top = mean_error(top);
  return r;
}

// The same protocol in LAMMPS (2 MPI ranks), from the same fill; its configurations are read
// from dumps into a copy of the scene's particles.
Outcome run_lammps_point(const std::string& lammps, const std::string& input, const EngineSetup& s, const Scene& scene,
                         long every, const std::string& dir) {
  const std::string data = dir + "/speed_error.data", log = dir + "/speed_error_lammps.log", dump = dir + "/speed_error.dump";
  double ztop = 0;
  for (int i = 0; i < scene.particles.n; ++i) ztop = std::max(ztop, scene.particles.x(i, 2));
  write_lammps_data(data, scene, scene.floor_z - 1.0, ztop + 2.0);
  std::ostringstream vars;
  vars << std::setprecision(17) << "-var data " << data << " -var steps " << 3 * samples * every << " -var theta 24 -var out "
       << dump << " -var perturb 0 -var floor " << scene.floor_z << " -var every " << every << " -var kn " << s.params.kn
       << " -var gamma_n " << s.params.gamma_n << " -var dt " << s.dt;
  bench::run_lammps(lammps, input, 2, log, vars.str());
  HostParticles p = scene.particles;
  auto load = [&](long step) {
    const bench::LammpsDump d = bench::read_lammps_dump(dump + "." + std::to_string(step));
    for (int i = 0; i < p.n; ++i) {
      const auto it = d.find(p.gid(i) + 1);
      if (it == d.end()) continue;  // base spheres are not dumped
      for (int c = 0; c < 3; ++c) { p.x(i, c) = it->second[c]; p.v(i, c) = it->second[3 + c]; }
    }
    return p;
  };
  int n_flowing = 0;
  for (int i = 0; i < p.n; ++i) n_flowing += p.flag(i) != Frozen;
  Outcome r;
  r.rate = bench::lammps_rate(log, n_flowing);
  r.overlap = mean_overlap(load(samples * every), scene.box);
  std::vector<double> phi, top;
  for (int k = 1; k <= samples; ++k) {
    const auto [f, v] = flow_sample(load((2 * samples + k) * every), scene);
    phi.push_back(f);
    top.push_back(v);
  }
  r.phi = mean_error(phi);
  r.top = mean_error(top);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  double tau = 4.0;
  std::string lammps = REPOSE_LAMMPS, input = REPOSE_LAMMPS_INPUT, dir = "/tmp";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--tau") tau = std::atof(v.c_str());
    else if (k == "--lammps") lammps = v;
    else if (k == "--input") input = v;
    else if (k == "--dir") dir = v;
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
  std::printf("# sweep kn gamma_n dt tc_over_dt p_steps_per_s wall_s_per_tau e_error tc_error ledger_per_tau mean_overlap "
              "phi_bulk phi_se v_top v_top_se\n");
  auto line = [](const std::string& sweep, const Point& pt, int n, long every, const Outcome& o, double e_err, double tc_err) {
    const double steps = 3.0 * samples * every, wall = n * steps / o.rate;
    std::printf("%s %.3e %.4g %.4e %.1f %.4e %.4e %.3e %.3e %.3e %.3e %.5f %.5f %.5f %.5f\n", sweep.c_str(), pt.kn, pt.gamma_n,
                pt.dt, hooke_contact_time(pt.kn, pt.gamma_n, 0.5) / pt.dt, o.rate, wall / (steps * pt.dt),
                e_err, tc_err, o.ledger, o.overlap, o.phi.mean, o.phi.error, o.top.mean, o.top.error);
    std::fflush(stdout);
  };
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
    const long every = std::max(1L, long(std::lround(tau / pt.dt)) / samples);
    line(pt.sweep, pt, spec.n_flowing, every, run_repose(s, scene, every), e_err, tc_err);
    // LAMMPS integrates the same model with the same scheme, so its impact errors are Repose's;
    // its ledger is not computed.
    if (!lammps.empty() && std::string(pt.sweep) != "seed")
      line(std::string("lammps-") + pt.sweep, pt, spec.n_flowing, every, run_lammps_point(lammps, input, s, scene, every, dir),
           NAN, NAN);
  }
  return 0;
}
