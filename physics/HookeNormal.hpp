#pragma once
// Linear (Hookean) normal contact, LAMMPS gran/hooke/history: F_n = k_n delta - m_eff gamma_n v_n.
#include <Kokkos_Core.hpp>

namespace repose {

struct HookeNormal {
  static constexpr const char* name = "hooke";
  // Factor that multiplies the whole spring-dashpot bracket (1 for Hooke).
  KOKKOS_INLINE_FUNCTION static double scale(double /*overlap*/, double /*reff*/) { return 1.0; }
  // Elastic energy stored in the normal spring.
  KOKKOS_INLINE_FUNCTION static double energy(double kn, double overlap, double /*reff*/) {
    return 0.5 * kn * overlap * overlap;
  }
};

}  // namespace repose
