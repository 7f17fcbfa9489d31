#pragma once
// Hertzian normal contact, LAMMPS gran/hertz/history: the Hooke bracket (normal and tangential)
// multiplied by sqrt(delta R_eff). With k_n = 4/3 E* this is Hertz's F = 4/3 E* sqrt(R*) delta^{3/2}
// (see ContactParams' material helper in physics/MaterialHertz.hpp).
#include <Kokkos_Core.hpp>
#include <cmath>

namespace repose {

struct HertzNormal {
  static constexpr const char* name = "hertz";
  KOKKOS_INLINE_FUNCTION static double scale(double overlap, double reff) {
    return std::sqrt(overlap * reff);
  }
  // Integral of k_n sqrt(R) delta^{3/2}: 2/5 k_n sqrt(R) delta^{5/2}.
  KOKKOS_INLINE_FUNCTION static double energy(double kn, double overlap, double reff) {
    return 0.4 * kn * overlap * overlap * std::sqrt(overlap * reff);
  }
};

}  // namespace repose
