// A roofline-style estimate for the step's two kernels on a chute too large for the caches.
// Measures the machine's memory bandwidth (STREAM triad, a = b + s c, on the default execution
// space), times the contact kernel and velocity Verlet on a dense pile of N flowing spheres (the
// paper's 8000 settled under 20 g for 10000 steps, tiled KX x KY over the periodic plane), and
// prints per particle-step the bytes each kernel must move at least (every array it touches once;
// a written array costs its read for ownership and its write-back) and its floating-point
// operations (counted by hand from the code, below), the bandwidth and flop rate achieved, and
// the time the kernel would take at the measured bandwidth: the distance from that roof.
//
//   bench_roofline [--tile 4 5] [--repeat 50]
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "core/ChuteScene.hpp"
#include "core/SoftSphereEngine.hpp"
#include "core/SceneEdits.hpp"

using namespace repose;
using Space = Kokkos::DefaultExecutionSpace;
using Clock = std::chrono::steady_clock;

namespace {

template <class F>
double best_seconds(int repeat, F run) {
  double best = 1e30;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = Clock::now();
    run();
    Kokkos::fence();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

// STREAM triad over three arrays of n doubles: bytes/s counting 2 reads and 1 write-allocate +
// write-back per element (32 bytes). 2^27 (3.2 GB in all) measures the memory; this machine
// reports a 512 MB L3, so 2^22 (100 MB, the size of the kernels' data at N = 160000) may fit it.
double triad_bandwidth(int n) {
  Kokkos::View<double*, Space> a("a", n), b("b", n), c("c", n);
  Kokkos::deep_copy(b, 1.0);
  Kokkos::deep_copy(c, 2.0);
  const double s = 3.0;
  const double t = best_seconds(10, [&] {
    Kokkos::parallel_for("repose::triad", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) { a(i) = b(i) + s * c(i); });
  });
  return 32.0 * n / t;
}

// The paper's chute, settled into a dense pile, repeated kx x ky times.
HostParticles dense_pile(EngineSetup& setup, int kx, int ky) {
  const Scene scene = build_chute(ChuteSpec{});
  setup.box = scene.box;
  setup.walls = scene.walls(setup.params);
  EngineSetup heavy = setup;
  heavy.gravity.g = 20.0;
  SoftSphereEngine<Space, HookeHistory, true> settle(heavy, scene.particles, {});
  settle.run(10000);
  return tiled(settle.host_state(), setup.box, kx, ky);
}

// Hand counts (ContactLoop.hpp, ContactLaw.hpp, CundallStrack.hpp, VelocityVerlet.hpp; + - * /
// and sqrt one each, compares not counted): a neighbour entry's distance test (difference,
// minimum image, squared distance, contact radius) 12; a contact evaluated from one side (the
// full list evaluates each twice) 190, of which geometry 25, normal force and its ledger parts 30,
// Cundall-Strack without the sliding branch 80, torques and the per-particle sums 55.
constexpr double flops_per_entry = 12, flops_per_contact_side = 190, flops_integrate = 38;

// Compulsory bytes (see the header): per flowing particle, reads of x v omega (72), radius mass
// gid flag count (29), the ledger's dissipated (24, also written) and its wall spring (24, also
// written); writes of f torque (48), elastic, contacts, max_overlap (36). Per entry: neigh (4),
// the spring written (24; read too where in contact).
struct Bytes {
  double reads, writes;
  double traffic() const { return reads + 2 * writes; }
  double footprint() const { return reads + writes; }  // distinct bytes, at most
};
Bytes contact_bytes(double entries, double contact_sides) {
  return {72 + 29 + 24 + 24 + 4 * entries + 24 * contact_sides, 48 + 36 + 24 + 24 + 24 * entries};
}
// Velocity Verlet, both halves: initial reads flag mass radius f torque (65) and x v omega (72),
// writes x v omega; final reads flag mass radius f torque and v omega (113), writes v omega.
constexpr double integrate_bytes = (65 + 72 + 72) + (113 + 48);

}  // namespace

int main(int argc, char** argv) {
  Kokkos::ScopeGuard kokkos(argc, argv);
  int kx = 4, ky = 5, repeat = 50;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--tile" && i + 2 < argc) { kx = std::stoi(argv[++i]); ky = std::stoi(argv[++i]); }
    else if (k == "--repeat" && i + 1 < argc) repeat = std::stoi(argv[++i]);
    else { std::fprintf(stderr, "bench_roofline: unknown option %s\n", k.c_str()); return 2; }
  }
  const double dram = triad_bandwidth(1 << 27), cache = triad_bandwidth(1 << 22);
  EngineSetup setup;
  const HostParticles pile = dense_pile(setup, kx, ky);
  SoftSphereEngine<Space, HookeHistory, true> e(setup, pile, {});
  e.run(200);  // springs and the neighbour list of the tiled state
  const Thermo th = e.thermo();
  const int n = e.particles().n;
  double entries = 0;
  const auto count = e.neighbor_list().count;
  Kokkos::parallel_reduce("repose::count_entries", Kokkos::RangePolicy<Space>(0, n),
      KOKKOS_LAMBDA(int i, double& s) { s += count(i); }, entries);
  entries /= th.n_flowing;
  const double contact_sides = th.z_all;  // contacts per flowing particle, each evaluated from its side

  WallSet walls;
  walls.count = int(setup.walls.size());
  for (int w = 0; w < walls.count; ++w) walls.wall[w] = setup.walls[w];
  ContactKernel<Space, HookeHistory, true> contact{e.particles(), e.neighbor_list(), e.stats(), setup.params, walls,
                                                   setup.box, setup.gravity.vector(), setup.dt, 0.0, true};
  const double t_contact = best_seconds(repeat, [&] { contact.run(); }) / th.n_flowing;
  VelocityVerlet<Space, true> vv{e.particles(), 0.0};  // dt = 0: the state stays put
  const double t_integrate = best_seconds(repeat, [&] { vv.initial(); vv.final(); }) / th.n_flowing;

  const double b_contact = contact_bytes(entries, contact_sides).traffic();
  const double f_contact = flops_per_entry * entries + flops_per_contact_side * contact_sides;
  std::printf("# %s, %d threads; %d flowing spheres (tiled %d x %d), %.2f neighbour entries and %.2f contacts per flowing sphere\n",
              Space::name(), int(Space().concurrency()), th.n_flowing, kx, ky, entries, contact_sides);
  const double data_mb = contact_bytes(entries, contact_sides).footprint() * n / 1e6;
  const double bw = std::max(dram, cache);  // the roof: the best the machine showed
  std::printf("bandwidth (STREAM triad): 3.2 GB arrays %.2f GB/s, 100 MB arrays %.2f GB/s (roof: the larger); the kernels touch ~%.0f MB\n",
              dram / 1e9, cache / 1e9, data_mb);
  std::printf("%-16s %12s %10s %10s %10s %12s %14s %10s\n", "kernel", "ns/p-step", "bytes", "flops", "GB/s", "GFlop/s",
              "roof ns/p-step", "of roof");
  auto line = [&](const char* name, double t, double bytes, double flops) {
    std::printf("%-16s %12.1f %10.0f %10.0f %10.2f %12.2f %14.1f %9.0f%%\n", name, t * 1e9, bytes, flops, bytes / t / 1e9,
                flops / t / 1e9, bytes / bw * 1e9, 100.0 * (bytes / bw) / t);
  };
  line("contact forces", t_contact, b_contact, f_contact);
  line("velocity Verlet", t_integrate, integrate_bytes, flops_integrate);
  return 0;
}
