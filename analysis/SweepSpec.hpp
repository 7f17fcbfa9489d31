#pragma once
// The parameters of `repose sweep` ([sweep] in the configuration; analysis/AngleSweep.hpp).
//   Steady: the window-mean kinetic energy per flowing particle changed by less than
//   steady_tolerance (relative) between the last two pairs of consecutive windows and across the
//   last min_windows; with steady_test = "relaxation" also the fitted exponential relaxation
//   (analysis/RelaxationFit.hpp) projects the last window within steady_tolerance of its end.
//   Stopped: the kinetic energy per flowing particle at the end of a window is below ke_stop.
//   Started (raising theta from rest): it is above ke_start at the end of a window.
//   A continuous tilt (tilt_rate > 0) raises theta within one stage instead of from stage to stage;
//   a continuous lowering (lower_rate > 0) lowers it so.
namespace repose {

struct SweepSpec {
  double theta_start = 24.0, theta_end = 18.0;  // degrees; lowered from start towards end
  double step = 0.5;          // degrees between stages
  double fine_step = 0.1;     // ... below fine_below
  double fine_below = -90.0;  // default: never
  long window = 20000;        // steps per window of the steady/stopped test
  int min_windows = 3, max_windows = 25;
  double steady_tolerance = 0.05;
  bool relaxation_test = false;  // steady_test = "relaxation" (default "change")
  double ke_stop = 1e-6;      // m g d per flowing particle
  int bisections = 3;
  double raise_step = 0.5;    // degrees, when raising theta from rest to find theta_m
  double raise_max = 30.0;
  // Set (raise_from key): the scene is a pile at rest at raise_from degrees, and the sweep only
  // raises it from there (no lowering, no theta_r): how a raise carries into a new checkout.
  bool raise_only = false;
  double raise_from = 0;
  double ke_start = 1e-3;
  // > 0: the raise is one continuous tilt at tilt_rate degrees per unit time from the pile at
  // rest up to raise_max (analysis/TiltRamp.hpp), the gravity updated every tilt_every steps,
  // instead of stages raise_step apart; the flow has started when KE/N passes ke_start.
  double tilt_rate = 0;
  long tilt_every = 1;
  // > 0: the lowering is one continuous ramp from theta_start down at lower_rate degrees per unit
  // time (updated every tilt_every steps) until KE/N at a window's end is below ke_stop, or
  // theta_end is reached; theta_r is bracketed by the thermo rows around KE/N's last fall below
  // ke_stop (no bisections), and the raise starts from the pile where the ramp left it.
  double lower_rate = 0;
  // Set: a hold. One stage at theta_start of max_windows windows, never judged steady (a flow
  // that stops ends it too), then done: no theta_r, no raising. Its end state is the
  // checkpoint's /sweep_progress/flowing, from which the next hold of a chain starts.
  bool hold = false;
};

}  // namespace repose
