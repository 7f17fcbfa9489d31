// Collisions per second of the event-driven engine on one core (issue 6): an elastic hard-sphere
// gas of N = 4 k^3 spheres in a periodic cube at volume fraction phi, after the lattice start has
// melted. Prints one line per (N, phi) with the event counts that explain the cost (cell
// crossings and re-predictions per collision) and the energy drift (elastic: round-off only).
//
//   bench_event_driven [--cells 30] [--collisions 2e7] [--phi 0.3]     (k = 30: N = 108000;
//   without --phi, phi = 0.3 and then 0.1)
#include <Kokkos_Core.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/GasScene.hpp"
#include "core/HardSphereSystem.hpp"

using namespace repose;

namespace {

void measure(int cells, double phi, double collisions) {
  GasSpec spec;
  spec.cells = cells;
  spec.phi = phi;
  const Gas gas = build_gas(spec);
  HardSphereSetup s;
  s.box = gas.box;
  s.periodic_z = true;
  s.rule.e = 1.0;
  HardSphereSystem sys(s, gas.particles);
  sys.run_until(2.0);  // melt the lattice
  const HardSphereCounters c0 = sys.counters();
  const double e0 = sys.kinetic_energy();
  // Collision rate per unit time from Enskog: N/2 * 4 n sigma^2 g0 sqrt(pi T); T = 1.
  const double n = 6 * phi / 3.14159265358979323846, g0 = (1 - phi / 2) / std::pow(1 - phi, 3);
  const double rate = 0.5 * sys.size() * 4 * n * g0 * std::sqrt(3.14159265358979323846);
  const auto start = std::chrono::steady_clock::now();
  sys.run_until(2.0 + collisions / rate);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const HardSphereCounters& c = sys.counters();
  const double done = double(c.collisions() - c0.collisions());
  std::printf("N %7d  phi %.2f  collisions %.3g  wall %.2f s  collisions/s %.3g  cell/coll %.2f  repredict/coll %.2f  "
              "energy drift %.1e\n",
              sys.size(), phi, done, wall, done / wall, (c.cell - c0.cell) / done, (c.repredicted - c0.repredicted) / done,
              sys.kinetic_energy() / e0 - 1);
}

}  // namespace

int main(int argc, char** argv) {
  Kokkos::ScopeGuard kokkos(argc, argv);
  int cells = 30;
  double collisions = 2e7;
  std::vector<double> phis = {0.3, 0.1};
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string a = argv[k];
    if (a == "--cells") cells = std::atoi(argv[k + 1]);
    else if (a == "--collisions") collisions = std::atof(argv[k + 1]);
    else if (a == "--phi") phis = {std::atof(argv[k + 1])};
  }
  for (double phi : phis) measure(cells, phi, collisions);
}
