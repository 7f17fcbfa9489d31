#pragma once
// A binary impact: two equal spheres meeting at relative speed `speed`, the relative velocity at
// `angle` from the line of centres (0: head-on), or one sphere hitting a flat wall (the plane
// z = 0) the same way. They start a tenth of a radius apart. In any unit system (SI in the
// example examples/impact_si.toml): the scene only places what it is given.
#include "core/ChuteScene.hpp"

namespace repose {

struct ImpactSpec {
  double radius = 0.5;
  double density = 6.0 / 3.14159265358979323846;
  double speed = 1.0;
  double angle_deg = 0.0;
  bool wall = false;  // true: a sphere onto the wall z = 0; false: two spheres
};

Scene build_impact(const ImpactSpec& spec);

}  // namespace repose
