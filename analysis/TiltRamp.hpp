#pragma once
// A ramp of the tilt (sweep.tilt_rate; sweep.lower_rate, rate < 0): theta changes at `rate` degrees
// per unit time from theta0 at step0. The engines hold a constant gravity over a run of steps, so
// the ramp is applied as a fine staircase: the gravity is set anew every `every` steps, to the
// ramp's angle at the mean time of the force evaluations it serves (steps s+1 ... s+every after
// the interval's first step s). For a linear ramp that makes the impulse of each interval exact to
// second order in every * dt; with every = 1 each force is evaluated at the ramp's own angle
// (tests/unit/test_tilt_ramp.cpp).
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/Engine.hpp"

namespace repose {

struct TiltRamp {
  double theta0 = 0;  // degrees at step0
  double rate = 0;    // degrees per unit time
  double dt = 0;
  long step0 = 0;
  long every = 1;     // steps between gravity updates
  // The ramp ends at these and holds there (a raise's raise_max, a lowering's theta_end), so
  // that the last window of a ramp does not run past its end.
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();

  double held(double theta) const { return std::clamp(theta, lo, hi); }
  // The ramp's angle at `step` (what a run log and the thermo rows show).
  double theta_at(long step) const { return held(theta0 + rate * dt * double(step - step0)); }
  // The first step of the interval that step s (the last completed step) starts or lies in.
  long interval_start(long s) const { return step0 + (s - step0) / every * every; }
  long interval_end(long s) const { return interval_start(s) + every; }
  // The angle the gravity holds while the interval that contains s runs.
  double theta_over(long s) const {
    return held(theta0 + rate * dt * (double(interval_start(s) - step0) + 0.5 * double(every + 1)));
  }
};

// Runs `steps` steps of `engine` with its gravity (magnitude g) following the ramp, set at each
// interval's start; record_contacts as Engine::run, on the last step.
inline void run_tilting(Engine& engine, const TiltRamp& ramp, double g, long steps, bool record_contacts) {
  const long end = engine.step() + steps;
  while (engine.step() < end) {
    const long s = engine.step();
    const long next = std::min(end, ramp.interval_end(s));
    const Gravity held{g, ramp.theta_over(s)};
    // Only where it changes: the event-driven engine rebuilds its predictions on every call.
    if (engine.setup().gravity.theta_deg != held.theta_deg || engine.setup().gravity.g != g) engine.set_gravity(held);
    engine.run(next - s, record_contacts && next == end);
  }
}

}  // namespace repose
