#pragma once
// Puts particles back into the box in x and y (done before each neighbour build, as LAMMPS does),
// counting the images so that unwrapped positions (MSD, gravitational energy) stay available.
#include <Kokkos_Core.hpp>

#include "core/Box.hpp"
#include "core/Particles.hpp"

namespace repose {

template <class Space>
void wrap_periodic(const Particles<Space>& p, const Box& box) {
  const auto x = p.x;
  const auto image = p.image;
  const Box b = box;
  Kokkos::parallel_for("repose::wrap_periodic", Kokkos::RangePolicy<Space>(0, p.n), KOKKOS_LAMBDA(int i) {
    for (int d = 0; d < 2; ++d) {
      const double len = b.hi[d] - b.lo[d];
      while (x(i, d) >= b.hi[d]) { x(i, d) -= len; ++image(i, d); }
      while (x(i, d) < b.lo[d]) { x(i, d) += len; --image(i, d); }
    }
  });
}

// Largest squared displacement since the last neighbour build; NaN when any position is not finite.
template <class Space>
double max_displacement2(const Particles<Space>& p) {
  const auto x = p.x, x0 = p.x_build;
  double m = 0;
  Kokkos::parallel_reduce("repose::max_displacement", Kokkos::RangePolicy<Space>(0, p.n),
      KOKKOS_LAMBDA(int i, double& mx) {
        const double dx = x(i, 0) - x0(i, 0), dy = x(i, 1) - x0(i, 1), dz = x(i, 2) - x0(i, 2);
        double d2 = dx * dx + dy * dy + dz * dz;
        if (!(d2 <= 1e300)) d2 = 1e308;  // NaN or Inf: made visible through the max
        if (d2 > mx) mx = d2;
      },
      Kokkos::Max<double>(m));
  return m >= 1e308 ? NAN : m;
}

}  // namespace repose
