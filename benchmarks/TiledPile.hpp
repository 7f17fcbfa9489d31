#pragma once
// A settled pile repeated kx x ky times over the periodic plane: the copies join seamlessly (the
// box is periodic in x and y), springs restart at zero. A dense pile of 10^6 spheres without an
// hour of settling (bench_scaling --tile, bench_roofline).
#include <algorithm>
#include <cstdint>

#include "core/Box.hpp"
#include "core/Particles.hpp"

namespace repose {

// The particles of `in` repeated kx x ky times over `box`, which grows to match; new gids.
inline HostParticles tiled(const HostParticles& in, Box& box, int kx, int ky) {
  const double lx = box.length(0), ly = box.length(1);
  HostParticles out(in.n * kx * ky);
  std::int64_t max_gid = 0;
  for (int i = 0; i < in.n; ++i) max_gid = std::max(max_gid, in.gid(i));
  int row = 0;
  for (int a = 0; a < kx; ++a)
    for (int b = 0; b < ky; ++b)
      for (int i = 0; i < in.n; ++i, ++row) {
        for (int d = 0; d < 3; ++d) {
          out.x(row, d) = in.x(i, d) + (d == 0 ? a * lx : d == 1 ? b * ly : 0.0);
          out.x_build(row, d) = out.x(row, d);
          out.v(row, d) = in.v(i, d);
          out.omega(row, d) = in.omega(i, d);
        }
        out.radius(row) = in.radius(i);
        out.mass(row) = in.mass(i);
        out.flag(row) = in.flag(i);
        out.gid(row) = in.gid(i) + (a * ky + b) * (max_gid + 1);
      }
  box.hi[0] = box.lo[0] + kx * lx;
  box.hi[1] = box.lo[1] + ky * ly;
  return out;
}

}  // namespace repose
