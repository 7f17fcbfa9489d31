#pragma once
// A contact law = a normal model (Hooke, Hertz) x a tangential model (Frictionless, CundallStrack)
// x a rolling model (NoRolling, ConstantTorqueRolling), composed at compile time like HOOMD-blue's
// pair evaluators: the generic contact loop in core/ calls evaluate() and never knows which law it
// runs; a frictionless law carries no history, a law without rolling resistance no spin difference.
#include "physics/ContactGeometry.hpp"
#include "physics/ContactParams.hpp"
#include "physics/CundallStrack.hpp"
#include "physics/Frictionless.hpp"
#include "physics/HertzNormal.hpp"
#include "physics/HookeNormal.hpp"
#include "physics/RollingResistance.hpp"

namespace repose {

template <class Normal, class Tangential, class Rolling = NoRolling>
struct ContactLaw {
  using normal_model = Normal;
  using tangential_model = Tangential;
  static constexpr bool has_history = Tangential::has_history;
  static constexpr bool needs_rotation = Tangential::has_history;
  static constexpr bool has_rolling = Rolling::active;
  static_assert(!has_rolling || has_history, "rolling resistance needs friction (spinning spheres)");

  // Evaluates the contact of i with its partner; `shear` is the pair's tangential spring, advanced
  // by one step when `update` (false only for the force evaluation before the first step).
  // The arithmetic is LAMMPS' (pair_gran_hooke_history.cpp) so that the two codes agree to round-off.
  KOKKOS_FORCEINLINE_FUNCTION static ContactForce evaluate(const ContactParams& p, double dt,
                                                      const ContactGeometry& g, Vec3& shear,
                                                      bool update = true) {
    ContactForce out;
    const double rsqinv = g.rinv * g.rinv;
    const double vnnr = dot(g.vr, g.del);
    const Vec3 vn = (vnnr * rsqinv) * g.del;
    const double scale = Normal::scale(g.overlap, g.reff);
    double ccel = (p.kn * g.overlap * g.rinv - g.meff * p.gamma_n * vnnr * rsqinv) * scale;
    if (p.limit_damping && ccel < 0.0) ccel = 0.0;
    out.f = ccel * g.del;
    out.fn = ccel * g.r;
    out.energy_n = Normal::energy(p.kn, g.overlap, g.reff);
    out.fd_n = (ccel - p.kn * g.overlap * g.rinv * scale) * g.del;  // force minus its spring part
    if constexpr (Tangential::has_history) {
      const Vec3 vt = g.vr - vn;
      const Vec3 vtr = vt + cross(g.del, g.wr);  // contact-point velocity, rotation included
      Tangential::apply(p, dt, scale, g, vtr, shear, update, out);
    }
    if constexpr (has_rolling) Rolling::apply(p, dt, g, out);
    return out;
  }
};

using HookeFrictionless = ContactLaw<HookeNormal, Frictionless>;
using HookeHistory = ContactLaw<HookeNormal, CundallStrack>;
using HertzFrictionless = ContactLaw<HertzNormal, Frictionless>;
using HertzHistory = ContactLaw<HertzNormal, CundallStrack>;
using HookeRolling = ContactLaw<HookeNormal, CundallStrack, ConstantTorqueRolling>;
using HertzRolling = ContactLaw<HertzNormal, CundallStrack, ConstantTorqueRolling>;

}  // namespace repose
