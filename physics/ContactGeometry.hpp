#pragma once
// What a contact law needs to know about one contact, computed by the generic contact loop
// (core/ContactLoop.hpp) for particle pairs and for walls alike.
#include "core/Vec3.hpp"

namespace repose {

struct ContactGeometry {
  Vec3 del;       // centre of i minus centre of its partner (or the contact point's image on a wall)
  double r;       // |del|
  double rinv;    // 1 / r
  double overlap; // radsum - r > 0
  double reff;    // R_i R_j / (R_i + R_j), or R_i on a wall
  double meff;    // m_i m_j / (m_i + m_j); m_i when the partner is frozen or a wall (infinite mass)
  Vec3 vr;        // v_i - v_j
  Vec3 wr;        // (R_i omega_i + R_j omega_j) / r: rotational part of the contact-point velocity
  Vec3 wrel;      // omega_i - omega_j (omega_i on a wall): filled only for laws with rolling resistance
};

// The outcome of one contact evaluation, seen from particle i.
struct ContactForce {
  Vec3 f;                // total force on i
  Vec3 ft;               // its tangential part (the loop turns it into torques)
  double fn = 0;         // signed normal force magnitude (negative: attractive dashpot)
  double energy_n = 0;   // elastic energy stored in the normal spring
  double energy_t = 0;   // and in the tangential spring
  // The non-conservative parts of f: the normal dashpot (or, while clipped, minus the spring) and
  // the tangential dashpot. The loop turns them into dissipated power with the full-step velocity.
  Vec3 fd_n, fd_t;
  bool sliding = false;  // the tangential force is at the Coulomb limit
  Vec3 torque_roll;      // rolling-resistance torque on i (its partner gets the opposite)
};

}  // namespace repose
