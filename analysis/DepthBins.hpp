#pragma once
// Bins in z of fixed width from a fixed origin below the initial packing; particles beyond the
// last bin are counted in it (a saltating particle far above the flow lands in the top bin).
#include <Kokkos_Core.hpp>
#include <cmath>
#include <vector>

#include "core/Particles.hpp"
#include "core/Vec3.hpp"

namespace repose {

struct DepthBins {
  double z0 = 0, width = 1;
  int count = 1;

  template <class Space>
  static DepthBins covering(const Particles<Space>& p, double width) {
    double lo = 0, hi = 0;
    const auto x = p.x;
    Kokkos::parallel_reduce("repose::bins_lo", Kokkos::RangePolicy<Space>(0, p.n),
        KOKKOS_LAMBDA(int i, double& m) { if (x(i, 2) < m) m = x(i, 2); }, Kokkos::Min<double>(lo));
    Kokkos::parallel_reduce("repose::bins_hi", Kokkos::RangePolicy<Space>(0, p.n),
        KOKKOS_LAMBDA(int i, double& m) { if (x(i, 2) > m) m = x(i, 2); }, Kokkos::Max<double>(hi));
    DepthBins b;
    b.width = width;
    b.z0 = std::floor((lo - 1.0) / width) * width;  // room for the spheres' lower halves
    b.count = int(std::ceil((1.5 * (hi - b.z0) + 2.0) / width));  // room for a dilating flow
    return b;
  }

  // As three numbers, for checkpoints: the bins are fixed by the particles at the start of a run,
  // so a continuation must take them from the checkpoint, not from its own first state.
  std::vector<double> as_vector() const { return {z0, width, double(count)}; }
  static DepthBins from_vector(const std::vector<double>& v) {
    DepthBins b;
    b.z0 = v.at(0);
    b.width = v.at(1);
    b.count = int(v.at(2));
    return b;
  }

  KOKKOS_INLINE_FUNCTION int of(double z) const {
    const int b = int(::floor((z - z0) / width));
    return b < 0 ? 0 : (b >= count ? count - 1 : b);
  }
  KOKKOS_INLINE_FUNCTION double lo(int b) const { return z0 + b * width; }
  KOKKOS_INLINE_FUNCTION double centre(int b) const { return z0 + (b + 0.5) * width; }

  // Volume of the sphere (centre z, radius r) inside bin b: pi * integral of (r^2 - u^2).
  KOKKOS_INLINE_FUNCTION double sphere_volume_in(int b, double z, double r) const {
    const double a = kmax(lo(b) - z, -r), c = kmin(lo(b) + width - z, r);
    if (c <= a) return 0.0;
    constexpr double pi = 3.14159265358979323846;
    return pi * (r * r * (c - a) - (c * c * c - a * a * a) / 3.0);
  }
  // Fraction of the segment from za to zb (the branch vector of a contact) inside bin b.
  KOKKOS_INLINE_FUNCTION double segment_fraction_in(int b, double za, double zb) const {
    const double s = kmin(za, zb), e = kmax(za, zb);
    if (e - s <= 0) return of(s) == b ? 1.0 : 0.0;
    double l = kmax(s, lo(b)), h = kmin(e, lo(b) + width);
    if (b == 0) l = s < lo(0) ? s : l;                       // the end bins take what lies beyond
    if (b == count - 1) h = e > lo(b) + width ? e : h;
    return h > l ? (h - l) / (e - s) : 0.0;
  }
};

}  // namespace repose
