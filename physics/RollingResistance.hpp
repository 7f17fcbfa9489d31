#pragma once
// Rolling resistance: a torque opposing the relative spin of the partners, of magnitude
// mu_roll R_eff |F_n| (the constant directional torque model, Zhou et al. 1999; LIGGGHTS'
// rolling_friction cdt, MercuryDPM's rolling friction without its spring). It turns what would
// roll forever on a flat wall into a rolling sphere that stops: a sphere rolling without slipping
// decelerates at 5/7 mu_roll g (tested). The torque is capped so that it cannot reverse the
// relative spin within one step (I_eff = 2/5 m_eff R_eff^2), which would make it chatter.
// NoRolling (the default, mu_roll = 0) compiles to nothing.
#include <cmath>

#include "physics/ContactGeometry.hpp"
#include "physics/ContactParams.hpp"

namespace repose {

struct NoRolling {
  static constexpr bool active = false;
  KOKKOS_FORCEINLINE_FUNCTION static void apply(const ContactParams&, double, const ContactGeometry&, ContactForce&) {}
};

struct ConstantTorqueRolling {
  static constexpr bool active = true;
  KOKKOS_FORCEINLINE_FUNCTION static void apply(const ContactParams& p, double dt, const ContactGeometry& g,
                                           ContactForce& out) {
    const double w = std::sqrt(norm2(g.wrel));
    if (w == 0.0) return;
    const double cap = 0.4 * g.meff * g.reff * g.reff * w / dt;
    const double m = kmin(p.mu_roll * g.reff * std::fabs(out.fn), cap);
    out.torque_roll = (-m / w) * g.wrel;
  }
};

}  // namespace repose
