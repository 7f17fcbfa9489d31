// The continuous tilt of analysis/TiltRamp.hpp on a free sphere, whose velocity under a gravity
// turning at a constant rate has a closed form: with theta(t) = theta0 + w t,
//   v_x(T) = (g / w) (cos theta0 - cos theta(T)),  v_z(T) = -(g / w) (sin theta(T) - sin theta0).
// Velocity Verlet integrates the force at the step times by the trapezoid rule, so with the
// gravity updated every step the engine is that close form to O(dt^2). With updates every K steps
// the staircase is checked exactly: the engine's velocity is the trapezoid sum of the forces the
// ramp's schedule says it held (brute force, to round-off), and its error against the closed form
// is the staircase's, (K^2 - 1) dt^2 w^2 / 24 relative (the spread of the K force times about the
// interval's mean), plus the last half-kick's. The event-driven
// engine flies exact parabolas between updates, so its velocity is the sum of the held gravities
// times the interval lengths; as each interval's angle is the one at the mean time of a soft
// engine's K force evaluations, it holds it dt / 2 late (an angle rate dt / 2 behind the ramp).
#include <gtest/gtest.h>

#include <cmath>

#include "Backends.hpp"
#include "SceneHelpers.hpp"
#include "analysis/TiltRamp.hpp"
#include "core/EventDrivenEngine.hpp"

namespace repose::test {

template <class Space>
class TiltRampTest : public ::testing::Test {};
TYPED_TEST_SUITE(TiltRampTest, Backends, BackendName);

constexpr double deg = pi / 180;
constexpr double theta0 = 10, rate = 10;  // degrees, degrees per unit time
constexpr long lead = 37;                 // steps at theta0 before the ramp begins

Vec3 gravity_at(double theta_deg) { return Gravity{1.0, theta_deg}.vector(); }

// v_x and v_z a free sphere gains over time T of the ramp from `start` (the closed form above).
Vec3 closed_form(double T, double start = theta0) {
  const double w = rate * deg, a = start * deg, b = (start + rate * T) * deg;
  return {(std::cos(a) - std::cos(b)) / w, 0.0, -(std::sin(b) - std::sin(a)) / w};
}

EngineSetup tilting_space() {
  EngineSetup s = free_space();
  s.gravity = {1.0, theta0};
  return s;
}

// One free sphere: `lead` steps at theta0, then `steps` of the ramp updated every `every` steps.
template <class Space>
Vec3 ramp_velocity(const EngineSetup& s, long steps, long every) {
  auto engine = make_engine<Space>(s, make_particles({{{10, 10, 10}}}));
  engine->run(lead);
  const TiltRamp ramp{theta0, rate, s.dt, engine->step(), every};
  run_tilting(*engine, ramp, 1.0, steps, false);
  EXPECT_EQ(engine->step(), lead + steps);
  const HostParticles p = engine->host_state();
  return {p.v(0, 0), p.v(0, 1), p.v(0, 2)};
}

// The trapezoid sum of the forces the schedule holds: at the ramp's start the force of theta0,
// at step j the angle of the interval containing step j - 1.
Vec3 scheduled_velocity(const EngineSetup& s, long steps, long every) {
  const TiltRamp ramp{theta0, rate, s.dt, lead, every};
  Vec3 v = (lead * s.dt) * gravity_at(theta0);
  for (long j = lead + 1; j <= lead + steps; ++j) {
    const double weight = j == lead + steps ? 0.5 : 1.0;
    v += (weight * s.dt) * gravity_at(ramp.theta_over(j - 1));
  }
  v += (0.5 * s.dt) * gravity_at(theta0);
  return v;
}

TYPED_TEST(TiltRampTest, UpdatedEveryStepItIsTheClosedForm) {
  const EngineSetup s = tilting_space();
  const long steps = 10000;  // 1 time unit: theta from 10 to 20 degrees
  const Vec3 v = ramp_velocity<TypeParam>(s, steps, 1);
  const Vec3 lead_v = (lead * s.dt) * gravity_at(theta0);
  const Vec3 expected = closed_form(steps * s.dt) + lead_v;
  // The trapezoid rule's error, T dt^2 g w^2 / 12, is 3e-11 here.
  EXPECT_NEAR(v.x, expected.x, 2e-9);
  EXPECT_NEAR(v.z, expected.z, 2e-9);
  EXPECT_GT(std::fabs(v.x - (lead_v.x + steps * s.dt * gravity_at(theta0).x)), 0.05);  // the ramp did act
}

TYPED_TEST(TiltRampTest, EveryKStepsItHoldsTheScheduledStaircase) {
  const EngineSetup s = tilting_space();
  const long steps = 10000;
  const Vec3 exact = closed_form(steps * s.dt) + (lead * s.dt) * gravity_at(theta0);
  const double w = rate * deg, dt2 = s.dt * s.dt, end = (theta0 + rate * steps * s.dt) * deg;
  const Vec3 turning{std::cos(end), 0.0, std::sin(end)};  // d g / d theta at the ramp's end
  for (long every : {50, 100, 200}) {
    const Vec3 v = ramp_velocity<TypeParam>(s, steps, every);
    const Vec3 sum = scheduled_velocity(s, steps, every);
    EXPECT_NEAR(v.x, sum.x, 1e-11) << every;
    EXPECT_NEAR(v.z, sum.z, 1e-11) << every;
    // The midpoint staircase errs by (K^2 - 1) dt^2 w^2 / 24 times the ramp's velocity; the last
    // half-kick, with the last interval's angle (K - 1) w dt / 2 behind the ramp, adds
    // (K - 1) dt^2 w / 4 along d g / d theta.
    const Vec3 expected = ((every * every - 1) * dt2 * w * w / 24) * closed_form(steps * s.dt) +
                          ((every - 1) * dt2 * w / 4) * turning;
    const Vec3 err = v - exact;
    EXPECT_NEAR(err.x, expected.x, 0.02 * std::sqrt(norm2(expected))) << every;
    EXPECT_NEAR(err.z, expected.z, 0.02 * std::sqrt(norm2(expected))) << every;
  }
}

TYPED_TEST(TiltRampTest, AtItsEndItHolds) {
  EngineSetup s = tilting_space();
  const long steps = 10000;
  const double end = 15, T1 = (end - theta0) / rate;  // reached halfway
  for (double sign : {1.0, -1.0}) {  // a raise to 15 deg, and the mirror lowering to 5 deg
    s.gravity = {1.0, sign * theta0};
    auto engine = make_engine<TypeParam>(s, make_particles({{{10, 10, 10}}}));
    TiltRamp ramp{sign * theta0, sign * rate, s.dt, 0, 1};
    (sign > 0 ? ramp.hi : ramp.lo) = sign * end;
    run_tilting(*engine, ramp, 1.0, steps, false);
    EXPECT_EQ(ramp.theta_at(steps), sign * end);
    // The ramp's closed form to T1, then the held gravity for the rest.
    Vec3 expected = closed_form(T1) + ((steps * s.dt - T1) * gravity_at(end));
    expected.x *= sign;
    const HostParticles p = engine->host_state();
    EXPECT_NEAR(p.v(0, 0), expected.x, 2e-9) << sign;
    EXPECT_NEAR(p.v(0, 2), expected.z, 2e-9) << sign;
  }
}

TEST(TiltRampEventDriven, FliesTheHeldGravities) {
  EngineSetup s = free_space();
  s.engine = "event_driven";
  s.gravity = {1.0, theta0};
  s.dt = 1e-3;
  s.box.hi[2] = 20;
  s.event_driven.periodic_z = true;
  using Host = Kokkos::DefaultHostExecutionSpace;
  EventDrivenEngine<Host> engine(s, make_particles({{{10, 10, 10}}}), {});
  const long steps = 2000, every = 50;
  const TiltRamp ramp{theta0, rate, s.dt, 0, every};
  run_tilting(engine, ramp, 1.0, steps, false);
  Vec3 expected;
  for (long k = 0; k < steps; k += every) expected += (every * s.dt) * gravity_at(ramp.theta_over(k));
  const HostParticles p = engine.host_state();
  EXPECT_NEAR(p.v(0, 0), expected.x, 1e-12);
  EXPECT_NEAR(p.v(0, 2), expected.z, 1e-12);
  // Against the ramp dt / 2 late: only the staircase's error, T (K dt w)^2 / 24 = 6e-6.
  const Vec3 late = closed_form(steps * s.dt, theta0 + rate * s.dt / 2);
  EXPECT_NEAR(p.v(0, 0), late.x, 1e-5);
  EXPECT_NEAR(p.v(0, 2), late.z, 1e-5);
}

}  // namespace repose::test
