#pragma once
// No tangential force: the contact carries no history and the particles need no rotation.
#include "physics/ContactGeometry.hpp"
#include "physics/ContactParams.hpp"

namespace repose {

struct Frictionless {
  static constexpr const char* name = "frictionless";
  static constexpr bool has_history = false;
  KOKKOS_FORCEINLINE_FUNCTION static void apply(const ContactParams&, double /*dt*/, double /*scale*/,
                                           const ContactGeometry&, const Vec3& /*vtr*/, Vec3& /*shear*/,
                                           bool /*update*/, ContactForce& /*out*/) {}
};

}  // namespace repose
