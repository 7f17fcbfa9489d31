#pragma once
// The restitution and contact time of a head-on binary impact of two equal spheres (v = 1) in the
// soft-sphere engine against the Hooke closed forms, mean |relative error| over 8 phases of the
// first touch within a step. Shared by bench_speed_error and bench_hard_sphere_limit.
#include <cmath>

#include "core/ChuteScene.hpp"
#include "core/Engine.hpp"
#include "core/ExecutionSpaces.hpp"
#include "physics/Restitution.hpp"

namespace repose {

// Mean |error| over contact phases of the restitution and the contact time of two equal spheres.
inline void impact_errors(double kn, double gamma_n, double dt, double& e_err, double& tc_err) {
  const double meff = 0.5;
  const double e = hooke_restitution(kn, gamma_n, meff), tc = hooke_contact_time(kn, gamma_n, meff);
  e_err = tc_err = 0;
  const int phases = 8;
  for (int k = 0; k < phases; ++k) {
    EngineSetup s;
    s.box.hi[0] = s.box.hi[1] = 20;
    s.gravity = {0.0, 0.0};
    s.params.kn = kn;
    s.params.kt = 2.0 / 7.0 * kn;
    s.params.gamma_n = gamma_n;
    s.params.gamma_t = 0.5 * gamma_n;
    s.friction = false;
    s.dt = dt;
    const double v0 = 1.0, gap = v0 * s.dt * (10.0 + (k + 0.5) / phases);
    HostParticles p(2);
    for (int i = 0; i < 2; ++i) {
      p.x(i, 0) = p.x(i, 1) = 10;
      p.x(i, 2) = 10 + (i ? 1 : -1) * (0.5 + 0.5 * gap);
      p.v(i, 2) = (i ? -0.5 : 0.5) * v0;
      p.radius(i) = 0.5;
      p.mass(i) = sphere_mass(0.5, 6.0 / 3.14159265358979323846);
      p.gid(i) = i;
    }
    auto engine = make_engine<DefaultSpace>(s, p);
    double t_on = -1, t_off = -1, prev = 0;
    for (long step = 1; step < 1000000 && t_off < 0; ++step) {
      engine->run(1);
      const HostParticles q = engine->host_state();
      const double overlap = 1.0 - (q.x(1, 2) - q.x(0, 2)), t = step * s.dt;
      if (t_on < 0 && overlap > 0) t_on = t - s.dt * overlap / (overlap - prev);
      if (t_on >= 0 && overlap <= 0) t_off = t - s.dt * overlap / (overlap - prev);
      prev = overlap;
    }
    const HostParticles q = engine->host_state();
    e_err += std::fabs((q.v(1, 2) - q.v(0, 2)) / v0 / e - 1.0) / phases;
    tc_err += std::fabs((t_off - t_on) / tc - 1.0) / phases;
  }
}

}  // namespace repose
