#pragma once
// Parameters of one contact law (particle-particle, or one wall). Reduced units: d = m = g = 1.
// Defaults are the paper's model: LAMMPS `gran/hooke/history 2e5 NULL 50 NULL 0.5 1`.
namespace repose {

struct ContactParams {
  double kn = 2.0e5;            // normal stiffness [m g / d]
  double kt = 2.0 / 7.0 * 2.0e5; // tangential stiffness; LAMMPS' default for NULL is 2/7 kn
  double gamma_n = 50.0;        // normal damping [1/tau], multiplied by m_eff
  double gamma_t = 25.0;        // tangential damping; LAMMPS' default for NULL is gamma_n / 2
  double mu = 0.5;              // Coulomb friction coefficient
  double mu_roll = 0.0;         // rolling resistance: torque mu_roll R_eff |F_n| (0: none)
  // false (LAMMPS default): the normal force may turn attractive at the end of a contact (the
  // dashpot pulls); true: it is clipped at zero (LAMMPS `limit_damping`).
  bool limit_damping = false;
};

}  // namespace repose
