// Whole-run benchmark of the paper's chute: Repose against LAMMPS (Debian's lmp, gran/hooke/history)
// and, where installed, LIGGGHTS (hooke/stiffness, tangential history) on the same initial
// configuration, same machine, same run. Prints particle-steps per second (flowing particles x
// steps / wall time of the step loop) for Repose on Serial (1 core) and OpenMP (all threads, with
// and without the energy ledger), the
// peers on 1 and 2 MPI ranks, the ratios, the largest position difference from LAMMPS on 1 rank at
// the end (the error column), and Repose's memory per particle.
//
//   bench_chute [--n 8000] [--steps 2000] [--prerun 80000] [--prerun-theta 0] [--skin 0.1] [--lammps lmp] [--input chute.in]
//               [--liggghts liggghts] [--liggghts-input chute.liggghts.in]   (--liggghts "": no LIGGGHTS rows)
#include <Kokkos_Core.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "core/ChuteScene.hpp"
#include "core/LammpsData.hpp"
#include "LammpsPeer.hpp"
#include "core/SoftSphereEngine.hpp"

using namespace repose;

namespace {

struct Args {
  int n = 8000;
  long steps = 2000, prerun = 80000;
  // The fill first collapses into a dense pile at prerun_theta (8 tau: the top falls ~13 d), then
  // the measured steps flow at 24 degrees.
  double prerun_theta = 0.0;
  // Neighbour skin of Repose and the peers. It changes the trajectories at round-off level only
  // (through the steps at which positions are wrapped into the box, and the peers' summation order).
  double skin = 0.1;
  std::string lammps = REPOSE_LAMMPS, input = REPOSE_LAMMPS_INPUT, dir = "/tmp";
  std::string liggghts = REPOSE_LIGGGHTS, liggghts_input = REPOSE_LIGGGHTS_INPUT;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--n") a.n = std::stoi(v);
    else if (k == "--steps") a.steps = std::stol(v);
    else if (k == "--prerun") a.prerun = std::stol(v);
    else if (k == "--prerun-theta") a.prerun_theta = std::stod(v);
    else if (k == "--skin") a.skin = std::stod(v);
    else if (k == "--lammps") a.lammps = v;
    else if (k == "--input") a.input = v;
    else if (k == "--liggghts") a.liggghts = v;
    else if (k == "--liggghts-input") a.liggghts_input = v;
    else if (k == "--dir") a.dir = v;
    else { std::fprintf(stderr, "bench_chute: unknown option %s\n", k.c_str()); std::exit(2); }
  }
  return a;
}

struct Timing { double rate = 0; HostParticles final_state; std::size_t bytes = 0; };

template <class Space>
Timing time_repose(const EngineSetup& s, const HostParticles& p, long steps, int n_flowing) {
  SoftSphereEngine<Space, HookeHistory, true> engine(s, p, {});  // (setup: first list and forces)
  Kokkos::fence();
  const auto t0 = std::chrono::steady_clock::now();
  engine.run(steps);
  Kokkos::fence();
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Timing t;
  t.rate = double(n_flowing) * steps / sec;
  t.final_state = engine.host_state();
  const auto& q = engine.particles();
  t.bytes = engine.neighbor_list().bytes() +
            (q.x.span() * 7 * sizeof(double)) + q.image.span() * sizeof(int) +  // 7 vector fields
            (q.radius.span() + q.mass.span()) * sizeof(double) + q.gid.span() * 8 + q.flag.span() +
            engine.stats().elastic.span() * 8 + engine.stats().dissipated.span() * 8 +
            engine.stats().contacts.span() * 4 + engine.stats().max_overlap.span() * 8 +
            engine.stats().wall_shear.span() * 8;
  return t;
}

struct PeerRun { double rate = 0; bench::LammpsDump x; };

// One peer run (LAMMPS or LIGGGHTS: both read the data file and take the same -var names).
PeerRun time_peer(const Args& a, const char* tag, const std::string& code, const std::string& input, const std::string& data,
                  int ranks, int n_flowing, double floor) {
  const std::string stem = a.dir + "/bench_" + tag + "_" + std::to_string(ranks);
  std::ostringstream vars;
  vars << "-var data " << data << " -var steps " << a.steps << " -var theta 24 -var out " << stem << ".dump -var perturb 0 -var floor "
       << floor << " -var skin " << a.skin;
  bench::run_lammps(code, input, ranks, stem + ".log", vars.str());
  return {bench::lammps_rate(stem + ".log", n_flowing), bench::read_lammps_dump(stem + ".dump")};
}

// The largest difference of a flowing sphere's position (x and y modulo the periods) from LAMMPS' dump.
template <class Position>
double max_difference(const bench::LammpsDump& lammps, long n, Position&& position, const Box& box) {
  double worst = 0;
  for (long k = 0; k < n; ++k) {
    long id;
    std::array<double, 3> x;
    if (!position(k, id, x)) continue;
    const auto it = lammps.find(id);
    if (it == lammps.end()) return NAN;
    for (int d = 0; d < 3; ++d) {
      double e = x[d] - it->second[d];
      if (d < 2) e -= box.length(d) * std::round(e / box.length(d));
      worst = std::max(worst, std::fabs(e));
    }
  }
  return worst;
}

double max_difference(const HostParticles& p, const PeerRun& l, const Box& box) {
  return max_difference(l.x, p.n, [&](long i, long& id, std::array<double, 3>& x) {
    id = p.gid(i) + 1;
    x = {p.x(i, 0), p.x(i, 1), p.x(i, 2)};
    return p.flag(i) != Frozen;
  }, box);
}

double max_difference(const PeerRun& other, const PeerRun& l, const Box& box) {
  std::vector<std::pair<long, std::array<double, 3>>> rows;
  for (const auto& [id, a] : other.x) rows.push_back({id, {a[0], a[1], a[2]}});
  return max_difference(l.x, long(rows.size()), [&](long k, long& id, std::array<double, 3>& x) {
    id = rows[k].first;
    x = rows[k].second;
    return true;
  }, box);
}

}  // namespace

int main(int argc, char** argv) {
  Kokkos::ScopeGuard kokkos(argc, argv);
  const Args a = parse(argc, argv);
  ChuteSpec spec;
  // About the paper's depth (h ~ 40) for any N: the 20 x 10 box grows by a whole factor in x and y.
  const double factor = std::max(1.0, std::round(std::sqrt(a.n / 8000.0)));
  spec.lx = 20 * factor;
  spec.ly = 10 * factor;
  spec.n_flowing = a.n;
  spec.fill_spacing = 1.02;  // a tight fill: the pile forms quickly
  Scene scene = build_chute(spec);
  EngineSetup s;
  s.box = scene.box;
  s.walls = scene.walls(s.params);
  s.gravity = {1.0, 24.0};
  s.skin = a.skin;
  std::printf("# chute %g x %g, %d flowing + %d base spheres; %ld steps at 24 deg measured after %ld steps at %g deg\n",
              spec.lx, spec.ly, a.n, scene.n_base, a.steps, a.prerun, a.prerun_theta);
  {
    EngineSetup settle = s;
    settle.gravity = {1.0, a.prerun_theta};
    auto pre = make_engine<Kokkos::DefaultExecutionSpace>(settle, scene.particles);
    pre->run(a.prerun);
    scene.particles = pre->host_state();
    const Thermo t = pre->thermo();
    std::printf("# state at start: z = %.2f (with base %.2f), KE/N = %.3g\n", t.z_flowing, t.z_all, t.ke_trans / t.n_flowing);
  }
  const std::string data = a.dir + "/bench_chute.data";
  double ztop = 0;
  for (int i = 0; i < scene.particles.n; ++i) ztop = std::max(ztop, scene.particles.x(i, 2));
  write_lammps_data(data, scene, scene.floor_z - 1.0, ztop + 2.0);
  const Scene start = read_lammps_data(data);

  const Timing serial = time_repose<Kokkos::Serial>(s, start.particles, a.steps, a.n);
  const Timing openmp = time_repose<Kokkos::DefaultExecutionSpace>(s, start.particles, a.steps, a.n);
  EngineSetup lean = s;
  lean.energy_ledger = false;  // run.energy_ledger = false: the same trajectory, no dissipation booked
  const Timing openmp_lean = time_repose<Kokkos::DefaultExecutionSpace>(lean, start.particles, a.steps, a.n);
  const PeerRun l1 = time_peer(a, "lammps", a.lammps, a.input, data, 1, a.n, scene.floor_z);
  const PeerRun l2 = time_peer(a, "lammps", a.lammps, a.input, data, 2, a.n, scene.floor_z);
  std::vector<PeerRun> liggghts;
  for (int ranks = 1; ranks <= 2 && !a.liggghts.empty(); ++ranks)
    liggghts.push_back(time_peer(a, "liggghts", a.liggghts, a.liggghts_input, data, ranks, a.n, scene.floor_z));
  const int threads = Kokkos::DefaultExecutionSpace::concurrency();
  std::printf("%-34s %14s %10s %14s\n", "code", "p-steps/s", "vs LAMMPS", "max|dx| vs LAMMPS(1)");
  std::printf("%-34s %14.4g %10s %14s\n", "LAMMPS 1 MPI rank", l1.rate, "1.00", "-");
  std::printf("%-34s %14.4g %10.2f %14.3g\n", "LAMMPS 2 MPI ranks", l2.rate, l2.rate / l1.rate, max_difference(l2, l1, s.box));
  for (std::size_t k = 0; k < liggghts.size(); ++k)
    std::printf("%-34s %14.4g %10.2f %14.3g\n", k ? "LIGGGHTS 2 MPI ranks" : "LIGGGHTS 1 MPI rank", liggghts[k].rate,
                liggghts[k].rate / l1.rate, max_difference(liggghts[k], l1, s.box));
  std::printf("%-34s %14.4g %10.2f %14.3g\n", "Repose Serial (1 core)", serial.rate, serial.rate / l1.rate,
              max_difference(serial.final_state, l1, s.box));
  char name[64];
  std::snprintf(name, sizeof name, "Repose %s (%d threads)", Kokkos::DefaultExecutionSpace::name(), threads);
  std::printf("%-34s %14.4g %10.2f %14.3g\n", name, openmp.rate, openmp.rate / l1.rate, max_difference(openmp.final_state, l1, s.box));
  std::snprintf(name, sizeof name, "Repose %s (%d thr.), no ledger", Kokkos::DefaultExecutionSpace::name(), threads);
  std::printf("%-34s %14.4g %10.2f %14.3g\n", name, openmp_lean.rate, openmp_lean.rate / l1.rate,
              max_difference(openmp_lean.final_state, l1, s.box));
  std::printf("ratio Repose(%d threads) / LAMMPS(2 ranks) = %.2f (%.2f without the energy ledger)\n", threads, openmp.rate / l2.rate,
              openmp_lean.rate / l2.rate);
  if (liggghts.size() == 2)
    std::printf("ratio Repose(%d threads) / LIGGGHTS(2 ranks) = %.2f\n", threads, openmp.rate / liggghts[1].rate);
  std::printf("Repose memory: %.0f bytes per particle (all state, neighbour list and contact history)\n",
              double(openmp.bytes) / start.particles.n);
  return 0;
}
