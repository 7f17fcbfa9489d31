#pragma once
// Closed forms of the linear spring-dashpot (Hooke) contact: contact time and restitution from
// (k_n, gamma_n, m_eff), and the inverse. Used to derive damping from a restitution coefficient,
// to check time steps, and as the truth in the impact tests.
#include <cmath>

namespace repose {

constexpr double pi = 3.14159265358979323846;

// Damped angular frequency omega = sqrt(k_n / m_eff - gamma_n^2 / 4) (damping force m_eff gamma_n v_n).
inline double hooke_omega(double kn, double gamma_n, double meff) {
  return std::sqrt(kn / meff - 0.25 * gamma_n * gamma_n);
}
// Contact time when the force may become attractive (limit_damping = false): t_c = pi / omega.
inline double hooke_contact_time(double kn, double gamma_n, double meff) {
  return pi / hooke_omega(kn, gamma_n, meff);
}
// Restitution coefficient e = exp(-gamma_n t_c / 2) for limit_damping = false.
inline double hooke_restitution(double kn, double gamma_n, double meff) {
  return std::exp(-0.5 * gamma_n * hooke_contact_time(kn, gamma_n, meff));
}
// With the force clipped at zero (limit_damping = true) the contact ends when k delta = m gamma |v|,
// before the overlap returns to zero. For the underdamped oscillator delta(t) = A e^{-bt} sin(wt),
// b = gamma/2, the force F = m (w0^2 delta + gamma delta') vanishes at w t* = pi - atan(2 b w / (w^2 - b^2))
// (w0^2 = w^2 + b^2), and e = |delta'(t*)| / delta'(0) = e^{-b t*} |cos(w t*) - (b/w) sin(w t*)|.
inline double hooke_contact_time_clipped(double kn, double gamma_n, double meff) {
  const double w = hooke_omega(kn, gamma_n, meff), b = 0.5 * gamma_n;
  return (pi - std::atan2(2 * b * w, w * w - b * b)) / w;
}
inline double hooke_restitution_clipped(double kn, double gamma_n, double meff) {
  const double w = hooke_omega(kn, gamma_n, meff), b = 0.5 * gamma_n;
  const double t = hooke_contact_time_clipped(kn, gamma_n, meff);
  return std::exp(-b * t) * std::fabs(std::cos(w * t) - b / w * std::sin(w * t));
}
// Inverse: damping and stiffness from a restitution coefficient and a contact time.
inline double gamma_from_restitution(double e, double tc) { return -2.0 * std::log(e) / tc; }
inline double kn_from_contact_time(double e, double tc, double meff) {
  const double l = std::log(e);
  return meff * (pi * pi + l * l) / (tc * tc);
}

// Hertz (elastic) head-on impact at relative speed v: maximum overlap, peak force and duration.
// 1/E* = sum (1 - nu^2) / E, 1/R* = sum 1/R; with Repose's Hertz law F = k_n sqrt(R* delta) delta,
// k_n = 4/3 E*.
inline double hertz_max_overlap(double estar, double rstar, double meff, double v) {
  return std::pow(15.0 * meff * v * v / (16.0 * estar * std::sqrt(rstar)), 0.4);
}
inline double hertz_contact_time(double estar, double rstar, double meff, double v) {
  return 2.868 * std::pow(meff * meff / (rstar * estar * estar * v), 0.2);
}
// Effective modulus of two spheres of one material, and of a sphere on a rigid wall.
inline double hertz_estar_pair(double E, double nu) { return E / (2.0 * (1.0 - nu * nu)); }
inline double hertz_estar_rigid(double E, double nu) { return E / (1.0 - nu * nu); }

}  // namespace repose
