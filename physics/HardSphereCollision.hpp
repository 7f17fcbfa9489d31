#pragma once
// The collision rule of the event-driven engine: an instantaneous impulse between two touching
// hard spheres (or a sphere and an infinitely massive obstacle: a frozen sphere or a wall).
// Normal restitution e (constant, or velocity dependent after Bizon et al. 1998), tangential
// restitution after Walton (beta0 when sticking, Coulomb-limited by mu when sliding), and the TC
// model of Luding & McNamara (1998): a collision is elastic and smooth when a partner collided
// less than t_c ago, which is what stops inelastic collapse.
#include <cmath>

#include "core/Vec3.hpp"

namespace repose {

struct HardSphereRule {
  double e = 0.9;      // normal restitution at and above v_bizon
  double mu = 0.0;     // Coulomb friction in a collision; 0: smooth spheres (no spin exchange)
  double beta0 = -1;   // tangential restitution when sticking; -1: smooth
  double v_bizon = 0;  // > 0: e(v_n) = 1 - (1 - e)(v_n / v_bizon)^{3/4} below v_bizon (elastic as v_n -> 0)
  double t_c = 0;      // TC model: elastic when a partner collided less than t_c ago; 0: off

  double restitution(double vn) const {
    if (v_bizon <= 0 || vn >= v_bizon) return e;
    return 1.0 - (1.0 - e) * std::pow(vn / v_bizon, 0.75);
  }
};

// One side of a collision: velocity, spin, inverse mass and inverse moment of inertia (both 0 for
// an obstacle), radius (0 for a wall: no lever arm).
struct CollisionBody {
  Vec3 v, omega;
  double inv_mass = 0, inv_inertia = 0, radius = 0;
};

// What a collision did: the impulse on a (b receives -J) and the kinetic energy it dissipated in
// the normal and the tangential direction.
struct CollisionOutcome {
  Vec3 impulse;
  double dissipated_normal = 0, dissipated_tangential = 0;
  double e = 1, beta = -1;  // the coefficients that applied
  double dissipated() const { return dissipated_normal + dissipated_tangential; }
};

// Applies the rule to a and b touching along the unit normal n (from a towards b); elastic = the
// TC model's verdict. The pair must be approaching (relative normal velocity > 0 along n).
inline CollisionOutcome collide(CollisionBody& a, CollisionBody& b, const Vec3& n, const HardSphereRule& rule, bool elastic) {
  // Relative velocity of the contact points; the normal and tangential parts decouple, each with its
  // own effective mass (m_n = reduced mass, 1/m_t adds the rotational compliances).
  const Vec3 g = a.v - b.v + cross(a.radius * a.omega + b.radius * b.omega, n);
  const double gn = dot(g, n);
  const Vec3 gt = g - gn * n;
  const double inv_mn = a.inv_mass + b.inv_mass;
  const double inv_mt = inv_mn + a.radius * a.radius * a.inv_inertia + b.radius * b.radius * b.inv_inertia;
  CollisionOutcome out;
  out.e = elastic ? 1.0 : rule.restitution(gn);
  out.beta = -1.0;
  const double gt_len = std::sqrt(norm2(gt));
  if (!elastic && rule.mu > 0 && gt_len > 0) {
    // Walton: the tangential impulse may not exceed mu times the normal one.
    const double sliding = -1.0 + rule.mu * (1.0 + out.e) * (inv_mt / inv_mn) * gn / gt_len;
    out.beta = std::fmin(rule.beta0, sliding);
  }
  const double jn = (1.0 + out.e) * gn / inv_mn, jt = (1.0 + out.beta) / inv_mt;
  out.impulse = -jn * n - jt * gt;
  // Each body's spin changes by R (n x J) / I; only J's tangential part has a moment (and smooth
  // spheres, jt = 0, keep their spin exactly).
  const Vec3 lever = cross(n, -jt * gt);
  a.v += a.inv_mass * out.impulse;
  b.v -= b.inv_mass * out.impulse;
  a.omega += (a.radius * a.inv_inertia) * lever;
  b.omega += (b.radius * b.inv_inertia) * lever;
  out.dissipated_normal = 0.5 * (1.0 - out.e * out.e) * gn * gn / inv_mn;
  out.dissipated_tangential = 0.5 * (1.0 - out.beta * out.beta) * norm2(gt) / inv_mt;
  return out;
}

}  // namespace repose
