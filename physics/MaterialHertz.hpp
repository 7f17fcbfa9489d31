#pragma once
// Hertz with material parameters (Young's modulus E, Poisson ratio nu), for SI-unit impact scenes.
// The Hertz evaluator's F = k_n sqrt(R* delta) delta equals Hertz' law when k_n = 4/3 E*; damping is
// given as a restitution-free gamma (LAMMPS hertz/history semantics: gamma_n scaled by sqrt(R* delta)).
#include "physics/ContactParams.hpp"
#include "physics/Restitution.hpp"

namespace repose {

inline ContactParams hertz_material_params(double E, double nu, double gamma_n, double mu, bool rigid_partner) {
  ContactParams p;
  const double estar = rigid_partner ? hertz_estar_rigid(E, nu) : hertz_estar_pair(E, nu);
  p.kn = 4.0 / 3.0 * estar;
  p.kt = 2.0 / 7.0 * p.kn;
  p.gamma_n = gamma_n;
  p.gamma_t = 0.5 * gamma_n;
  p.mu = mu;
  return p;
}

}  // namespace repose
