// The hard-sphere limit of the soft-sphere engine (issue 6; the first part of "speed against
// error"): a freely cooling gas (N = 2048, phi = 0.1, e = 0.7, frictionless, between flat walls at
// z = 0 and L, periodic in x and y) run by the event-driven engine (exact for hard spheres) and by
// the soft-sphere engine at growing k_n, with t_c / dt = 50 and gamma_n set so that e = 0.7 for a
// pair (and for a sphere on a wall, whose m_eff is twice as large). Both start from the same state.
// Each curve is the mean over 4 gases (seeds 1-4). For each k_n: the cost (wall seconds per tau of
// one gas), and the errors against the event-driven curve:
//   cooling: max over t in (0, t_end] of |T_soft(t) / T_hard(t) - 1| (T = 2 KE / 3N, translational),
//   restitution: of a head-on binary impact, against e (dt-limited, not k_n-limited);
// and the statistical floor of the cooling error: the same between the event-driven means of
// seeds 1-4 and of seeds 5-8 (a soft gas follows its own chaotic trajectory, so below this floor
// the comparison cannot resolve an error).
//
//   bench_hard_sphere_limit [--tend 6] [--full]   (--full adds k_n = 2e7: a few minutes)
#include <Kokkos_Core.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/Engine.hpp"
#include "core/ExecutionSpaces.hpp"
#include "core/GasScene.hpp"
#include "core/HardSphereSystem.hpp"
#include "physics/Restitution.hpp"
#include "ImpactErrors.hpp"

using namespace repose;

namespace {

constexpr double e = 0.7;

// gamma_n that gives restitution e for a pair of effective mass meff (the Hooke closed form).
double gamma_for(double kn, double meff) {
  const double l = std::log(e);
  return -2.0 * l * std::sqrt(kn / meff / (pi * pi + l * l));
}

std::vector<PlaneWall> walls(const Box& box, double kn) {
  PlaneWall floor, lid;
  lid.point = {0, 0, box.hi[2]};
  lid.normal = {0, 0, -1};
  for (PlaneWall* w : {&floor, &lid}) {
    w->params.kn = kn;
    w->params.gamma_n = gamma_for(kn, 1.0);
  }
  return {floor, lid};
}

double temperature(const HostParticles& p) {
  double s = 0;
  for (int i = 0; i < p.n; ++i)
    for (int d = 0; d < 3; ++d) s += p.mass(i) * p.v(i, d) * p.v(i, d);
  return s / (3.0 * p.n);
}

std::vector<double> hard_curve(const Gas& gas, const std::vector<double>& times, double& seconds_per_tau) {
  HardSphereSetup s;
  s.box = gas.box;
  s.rule.e = e;
  s.walls = walls(gas.box, 1.0);
  HardSphereSystem sys(s, gas.particles);
  HostParticles p(gas.particles.n);
  deep_copy_particles(p, gas.particles);
  std::vector<double> T;
  const auto start = std::chrono::steady_clock::now();
  for (double t : times) {
    sys.run_until(t);
    sys.copy_to(p);
    T.push_back(temperature(p));
  }
  seconds_per_tau = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / times.back();
  return T;
}

Gas gas_of(int seed) {
  GasSpec spec;
  spec.cells = 8;
  spec.phi = 0.1;
  spec.walls = true;
  spec.seed = seed;
  return build_gas(spec);
}

void add(std::vector<double>& sum, const std::vector<double>& x, double weight) {
  sum.resize(x.size(), 0.0);
  for (std::size_t k = 0; k < x.size(); ++k) sum[k] += weight * x[k];
}

double worst_ratio(const std::vector<double>& a, const std::vector<double>& b) {
  double w = 0;
  for (std::size_t k = 0; k < a.size(); ++k) w = std::max(w, std::fabs(a[k] / b[k] - 1));
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  double t_end = 6.0;
  bool full = false;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--tend" && k + 1 < argc) t_end = std::atof(argv[++k]);
    if (a == "--full") full = true;
  }
  Kokkos::ScopeGuard kokkos(argc, argv);
  const int seeds = 4;
  const Gas first = gas_of(1);
  std::vector<double> times;
  for (int k = 1; k <= 12; ++k) times.push_back(t_end * k / 12);
  double hard_cost = 0, cost = 0;
  std::vector<double> T_hard, T_other;
  for (int seed = 1; seed <= 2 * seeds; ++seed) {
    add(seed <= seeds ? T_hard : T_other, hard_curve(gas_of(seed), times, cost), 1.0 / seeds);
    hard_cost += cost / (2 * seeds);
  }
  const double floor = worst_ratio(T_other, T_hard);
  std::printf("# N %d phi 0.10 e %.2f, cooling to t = %.1f (T/T0 = %.3f); event-driven: %.3g s/tau; statistical floor %.2e\n",
              first.particles.n, e, t_end, T_hard.back() / (2.0 / 3.0 * 1.5), hard_cost, floor);
  std::printf("# kn t_c dt soft_s_per_tau cost_vs_event_driven cooling_error restitution_error\n");
  std::vector<double> kns = {2e3, 2e4, 2e5, 2e6};
  if (full) kns.push_back(2e7);
  for (double kn : kns) {
    EngineSetup s;
    s.box = first.box;
    s.gravity = {0.0, 0.0};
    s.friction = false;
    s.params.kn = kn;
    s.params.gamma_n = gamma_for(kn, 0.5);
    s.walls = walls(first.box, kn);
    const double tc = hooke_contact_time(kn, s.params.gamma_n, 0.5);
    s.dt = tc / 50;
    std::vector<double> T;
    const auto start = std::chrono::steady_clock::now();
    for (int seed = 1; seed <= seeds; ++seed) {
      auto engine = make_engine<DefaultSpace>(s, gas_of(seed).particles, [](const std::string&) {});
      std::vector<double> curve;
      long done = 0;
      for (double t : times) {
        const long target = long(std::lround(t / s.dt));
        engine->run(target - done);
        done = target;
        curve.push_back(temperature(engine->host_state()));
      }
      add(T, curve, 1.0 / seeds);
    }
    const double cost = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / (seeds * t_end);
    double e_err = 0, tc_err = 0;
    impact_errors(kn, s.params.gamma_n, s.dt, e_err, tc_err);
    std::printf("%.1e %.3e %.3e %.3e %.1f %.3e %.3e\n", kn, tc, s.dt, cost, cost / hard_cost, worst_ratio(T, T_hard), e_err);
    std::fflush(stdout);
  }
  return 0;
}
