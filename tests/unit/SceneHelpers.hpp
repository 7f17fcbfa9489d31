#pragma once
// Small hand-made scenes for the tests.
#include <vector>

#include "core/Engine.hpp"
#include "core/ChuteScene.hpp"

namespace repose::test {

struct Ball {
  double x[3], v[3] = {0, 0, 0}, w[3] = {0, 0, 0};
  double radius = 0.5;
  bool frozen = false;
};

inline HostParticles make_particles(const std::vector<Ball>& balls, double density = 6.0 / 3.14159265358979323846) {
  HostParticles p(int(balls.size()));
  for (int i = 0; i < p.n; ++i) {
    for (int d = 0; d < 3; ++d) { p.x(i, d) = balls[i].x[d]; p.v(i, d) = balls[i].v[d]; p.omega(i, d) = balls[i].w[d]; }
    p.radius(i) = balls[i].radius;
    p.mass(i) = sphere_mass(balls[i].radius, density);
    p.gid(i) = i;
    p.flag(i) = balls[i].frozen ? Frozen : Flowing;
  }
  return p;
}

// A setup without gravity in a large periodic box.
inline EngineSetup free_space(double lx = 20, double ly = 20) {
  EngineSetup s;
  s.box.hi[0] = lx; s.box.hi[1] = ly;
  s.gravity = {0.0, 0.0};
  return s;
}

}  // namespace repose::test
