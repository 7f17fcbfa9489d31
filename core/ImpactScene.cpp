#include "core/ImpactScene.hpp"

#include <cmath>

#include "physics/Restitution.hpp"

namespace repose {

Scene build_impact(const ImpactSpec& spec) {
  const double r = spec.radius, gap = 0.1 * r, a = spec.angle_deg * pi / 180.0;
  const double vt = spec.speed * std::sin(a), vn = spec.speed * std::cos(a);
  Scene s;
  for (int d = 0; d < 2; ++d) { s.box.lo[d] = 0; s.box.hi[d] = 20 * r; }
  const int n = spec.wall ? 1 : 2;
  s.particles.resize(n);
  HostParticles& p = s.particles;
  const double x0 = 10 * r;
  for (int i = 0; i < n; ++i) {
    p.x(i, 0) = p.x(i, 1) = x0;
    p.radius(i) = r;
    p.mass(i) = sphere_mass(r, spec.density);
    p.gid(i) = i;
    p.flag(i) = Flowing;
  }
  if (spec.wall) {
    p.x(0, 2) = r + gap;
    p.v(0, 0) = vt;
    p.v(0, 2) = -vn;
    s.has_floor = true;
    s.floor_z = 0;
  } else {
    // Centre-of-mass frame: each sphere carries half the relative velocity.
    p.x(0, 2) = 10 * r;
    p.x(1, 2) = 10 * r + 2 * r + gap;
    p.v(0, 0) = 0.5 * vt;  p.v(0, 2) = 0.5 * vn;
    p.v(1, 0) = -0.5 * vt; p.v(1, 2) = -0.5 * vn;
  }
  return s;
}

}  // namespace repose
