#pragma once
// The first time a polynomial gap function f(t) (degree <= 4) reaches zero while falling: when two
// bodies in ballistic flight first touch. Sphere against sphere is a quadratic, a sphere falling
// onto a frozen sphere a quartic, a sphere against a wall or a cell face a quadratic.
//
// Robust by construction rather than by a closed-form quartic: the roots of f' split [t0, t1] into
// pieces where f is monotone (found the same way, recursively), and the first falling piece that
// reaches f <= 0 holds the answer, refined by bisection-safeguarded Newton. Following Bannerman et
// al. (2014), a gap that is already negative (round-off left the bodies a hair inside each other)
// counts as touching as soon as it falls, so no collision is ever missed or repeated.
#include <cmath>
#include <limits>

namespace repose {

constexpr double never = std::numeric_limits<double>::infinity();

// f(t) = c[0] + c[1] t + ... + c[deg] t^deg.
struct Polynomial {
  double c[5] = {0, 0, 0, 0, 0};
  int deg = 0;

  double operator()(double t) const {
    double s = c[deg];
    for (int k = deg - 1; k >= 0; --k) s = s * t + c[k];
    return s;
  }
  Polynomial derivative() const {
    Polynomial d;
    d.deg = deg > 0 ? deg - 1 : 0;
    for (int k = 1; k <= deg; ++k) d.c[k - 1] = k * c[k];
    return d;
  }
};

namespace detail {

// The root of a monotone f on [a, b] with f(a), f(b) of opposite signs (or f(b) = 0).
inline double bracketed_root(const Polynomial& f, double a, double b) {
  const Polynomial df = f.derivative();
  const bool rising = f(a) < f(b);
  double t = 0.5 * (a + b);
  for (int it = 0; it < 100; ++it) {
    const double ft = f(t);
    if (ft == 0) return t;
    if ((ft < 0) == rising) a = t; else b = t;
    const double slope = df(t);
    double next = slope != 0 ? t - ft / slope : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);  // Newton left the bracket: bisect
    if (std::fabs(next - t) <= 4 * std::numeric_limits<double>::epsilon() * std::fmax(1.0, std::fabs(t))) return next;
    t = next;
  }
  return t;
}

// The real roots of f in the open interval (a, b), ascending; returns how many (<= deg).
inline int roots_in(const Polynomial& f, double a, double b, double* out) {
  if (f.deg == 0) return 0;
  if (f.deg == 1) {
    if (f.c[1] == 0) return 0;
    const double t = -f.c[0] / f.c[1];
    if (t > a && t < b) { out[0] = t; return 1; }
    return 0;
  }
  double cuts[6];
  int n_cuts = 0;
  cuts[n_cuts++] = a;
  n_cuts += roots_in(f.derivative(), a, b, cuts + 1);
  cuts[n_cuts++] = b;
  int n = 0;
  for (int k = 0; k + 1 < n_cuts; ++k) {
    const double fa = f(cuts[k]), fb = f(cuts[k + 1]);
    if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0)) out[n++] = bracketed_root(f, cuts[k], cuts[k + 1]);
  }
  return n;
}

// A polynomial of the written degree whose leading coefficients may vanish: its true degree.
inline Polynomial trimmed(Polynomial f) {
  while (f.deg > 0 && f.c[f.deg] == 0) --f.deg;
  return f;
}

}  // namespace detail

// The first t in [t0, t1] at which f <= 0 and f is falling; `never` if there is none. t1 may be
// `never`: no root lies beyond Cauchy's bound 1 + max |c_k / c_deg|.
inline double first_falling_zero(Polynomial f, double t0, double t1) {
  f = detail::trimmed(f);
  if (f.deg == 0) return never;
  double bound = 0;
  for (int k = 0; k < f.deg; ++k) bound = std::fmax(bound, std::fabs(f.c[k] / f.c[f.deg]));
  t1 = std::fmin(t1, 1.0 + bound);
  if (!(t1 > t0)) return never;
  double cuts[6];
  int n_cuts = 0;
  cuts[n_cuts++] = t0;
  n_cuts += detail::roots_in(f.derivative(), t0, t1, cuts + 1);
  cuts[n_cuts++] = t1;
  for (int k = 0; k + 1 < n_cuts; ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    const double fa = f(a), fb = f(b);
    if (!(fb < fa)) continue;  // rising or flat piece
    if (fa <= 0) return a;
    if (fb <= 0) return detail::bracketed_root(f, a, b);
  }
  return never;
}

// The same for a quadratic c0 + c1 t + c2 t^2 with c2 >= 0 (two spheres in relative free flight:
// c2 = |v|^2, c1 = 2 r.v, c0 = |r|^2 - sigma^2), in closed form and without cancellation.
inline double first_falling_zero_quadratic(double c0, double c1, double c2) {
  if (!(c1 < 0)) return never;  // receding or at rest relative to each other
  if (c0 <= 0) return 0;        // touching (or a hair inside) and approaching
  const double disc = c1 * c1 - 4 * c0 * c2;
  if (disc < 0) return never;
  return 2 * c0 / (-c1 + std::sqrt(disc));
}

// The same for h(t) = h0 - u t - b t^2 / 2, the gap to a plane ahead of a body moving at u towards
// it with acceleration b (a cell face, a wall), in closed form.
inline double first_falling_zero_drift(double h0, double u, double b) {
  if (b == 0) return u > 0 ? std::fmax(0.0, h0 / u) : never;
  if (h0 <= 0) {
    if (u > 0) return 0;
    if (b < 0) return never;  // moving away, and pulled away
    const double turn = -u / b;  // h rises until the turning point, then falls
    if (h0 + 0.5 * u * u / b <= 0) return turn;
    return (-u + std::sqrt(u * u + 2 * b * h0)) / b;
  }
  const double disc = u * u + 2 * b * h0;
  if (disc < 0) return never;  // turned back before reaching the plane
  if (u > 0) return 2 * h0 / (u + std::sqrt(disc));
  return b > 0 ? (-u + std::sqrt(disc)) / b : never;
}

}  // namespace repose
