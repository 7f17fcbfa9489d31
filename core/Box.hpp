#pragma once
// The simulation box: periodic in x and y with any lengths, open (free surface) in z.
#include "core/Vec3.hpp"

namespace repose {

struct Box {
  double lo[3] = {0, 0, 0};
  double hi[3] = {20, 10, 0};  // hi[2] is not a boundary: the top is free

  KOKKOS_INLINE_FUNCTION double length(int d) const { return hi[d] - lo[d]; }

  // Minimum-image separation in the periodic directions x and y.
  KOKKOS_INLINE_FUNCTION void minimum_image(Vec3& d) const {
    const double lx = hi[0] - lo[0], ly = hi[1] - lo[1];
    if (d.x > 0.5 * lx) d.x -= lx; else if (d.x < -0.5 * lx) d.x += lx;
    if (d.y > 0.5 * ly) d.y -= ly; else if (d.y < -0.5 * ly) d.y += ly;
  }
};

}  // namespace repose
