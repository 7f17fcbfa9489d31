#pragma once
// Numerical trouble is caught, not hidden: the time step against the shortest contact time at
// start, NaN/Inf every step, runaway overlaps every `check_every` steps. Each stops the run (or
// warns) with the particle, the step and the cure.
#include <Kokkos_Core.hpp>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>

#include "core/ContactLoop.hpp"
#include "core/EngineSetup.hpp"
#include "core/NumericalError.hpp"
#include "physics/Restitution.hpp"

namespace repose {

// Shortest contact time of a scene. Hooke: pi / omega for the lightest pair (m_eff = m_min / 2) and
// the lightest particle on a wall or the base (m_eff = m_min). Hertz depends on the impact speed;
// it is evaluated at v = max(2 v_max, sqrt(g d_min)), an upper bound of the collision speeds present.
inline double shortest_contact_time(const EngineSetup& s, const HostParticles& p) {
  double mmin = 1e300, rmin = 1e300, vmax = 0;
  for (int i = 0; i < p.n; ++i) {
    if (p.flag(i) == Frozen) continue;
    mmin = std::min(mmin, p.mass(i));
    rmin = std::min(rmin, p.radius(i));
    vmax = std::max(vmax, std::sqrt(p.v(i, 0) * p.v(i, 0) + p.v(i, 1) * p.v(i, 1) + p.v(i, 2) * p.v(i, 2)));
  }
  if (mmin > 1e299) return 1e300;
  auto tc = [&](const ContactParams& c, double meff, double reff) {
    if (s.normal_model == "hertz") {
      const double v = std::max(2.0 * vmax, std::sqrt(s.gravity.g * 2.0 * rmin));
      return hertz_contact_time(0.75 * c.kn, reff, meff, v);
    }
    const double w2 = c.kn / meff - 0.25 * c.gamma_n * c.gamma_n;
    return pi / std::sqrt(w2 > 0 ? w2 : c.kn / meff);  // overdamped: the undamped period bounds it
  };
  double t = tc(s.params, 0.5 * mmin, 0.5 * rmin);
  for (const auto& w : s.walls) t = std::min(t, tc(w.params, mmin, rmin));
  return t;
}

inline void check_time_step(const EngineSetup& s, const HostParticles& p,
                            const std::function<void(const std::string&)>& warn) {
  const double tc = shortest_contact_time(s, p);
  std::ostringstream m;
  m << "time step dt = " << s.dt << " against the shortest contact time t_c = " << tc << " (t_c/dt = "
    << tc / s.dt << ")";
  if (s.dt > tc / 10.0) {
    m << ": above t_c/10, contacts would not be resolved. Cure: set dt <= " << tc / 25.0 << " (t_c/25) or soften k_n.";
    throw NumericalError(m.str());
  }
  if (s.dt > tc / 25.0) warn("warning: " + m.str() + " is above t_c/25; results may depend on dt.");
}

// Called when a position turned NaN or Inf: finds the first such particle and stops the run.
template <class Space>
[[noreturn]] void report_nonfinite(const Particles<Space>& dev, long step) {
  HostParticles p(dev.n);
  deep_copy_particles(p, dev);
  for (int i = 0; i < p.n; ++i) {
    bool bad = false;
    for (int d = 0; d < 3; ++d) bad |= !std::isfinite(p.x(i, d)) || !std::isfinite(p.v(i, d)) || !std::isfinite(p.f(i, d));
    if (bad) {
      std::ostringstream m;
      m << "step " << step << ": particle " << p.gid(i) << " has a non-finite position, velocity or force "
        << "(x = " << p.x(i, 0) << " " << p.x(i, 1) << " " << p.x(i, 2) << ", f = " << p.f(i, 0) << " "
        << p.f(i, 1) << " " << p.f(i, 2) << "). Cure: reduce dt (the contact time must span >= 25 steps), "
        << "check the initial configuration for coincident particles.";
      throw NumericalError(m.str());
    }
  }
  throw NumericalError("step " + std::to_string(step) + ": a particle of another MPI rank has a non-finite "
                       "position, velocity or force (that rank names it)");
}

// The largest overlap (relative to the smaller diameter) among a process's contacts, and whose.
struct WorstOverlap {
  double ratio = 0;
  std::int64_t gid = -1;
};

template <class Space>
WorstOverlap worst_overlap(const Particles<Space>& p, const ContactStats<Space>& st) {
  const auto mo = st.max_overlap;
  using Pair = Kokkos::MaxLoc<double, int>;
  typename Pair::value_type result;
  Kokkos::parallel_reduce("repose::overlap_check", Kokkos::RangePolicy<Space>(0, p.n),
      KOKKOS_LAMBDA(int i, typename Pair::value_type& r) {
        if (mo(i) > r.val) { r.val = mo(i); r.loc = i; }
      },
      Pair(result));
  WorstOverlap w;
  if (p.n == 0 || result.val <= 0) return w;
  w.ratio = result.val;
  Kokkos::deep_copy(w.gid, Kokkos::subview(p.gid, result.loc));
  return w;
}

// Overlaps above 5% of the smaller diameter warn (once); above 20% the run stops.
inline void judge_overlap(const WorstOverlap& w, long step, const std::function<void(const std::string&)>& warn,
                          bool& warned) {
  if (w.ratio <= 0.05) return;
  std::ostringstream m;
  m << "step " << step << ": particle " << w.gid << " overlaps a partner by " << 100.0 * w.ratio
    << "% of the smaller diameter";
  if (w.ratio > 0.20)
    throw NumericalError(m.str() + " (limit 20%). Cure: stiffer contacts (k_n) for this load, or a "
                         "smaller dt; check for particles created inside each other.");
  if (!warned) warn("warning: " + m.str() + " (above 5%): k_n may be too soft for the load.");
  warned = true;
}

}  // namespace repose
