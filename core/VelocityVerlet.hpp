#pragma once
// Velocity Verlet for translation and rotation, step for step as LAMMPS `fix nve/sphere`
// (solid spheres, I = 2/5 m r^2). Frozen particles never move. A frictionless scene skips the
// rotational update (Rotate = false): its torques are zero and its spins never change.
#include <Kokkos_Core.hpp>

#include "core/Particles.hpp"

namespace repose {

template <class Space, bool Rotate>
struct VelocityVerlet {
  Particles<Space> p;
  double dt;

  // v(t + dt/2) = v(t) + dt/2 f/m, x(t + dt) = x(t) + dt v(t + dt/2), omega likewise.
  void initial() const { run<true>("repose::initial_integrate"); }
  // v(t + dt) = v(t + dt/2) + dt/2 f(t + dt)/m.
  void final() const { run<false>("repose::final_integrate"); }

  template <bool Drift>
  void run(const char* label) const {
    Kokkos::Profiling::pushRegion(label);
    const auto x = p.x, v = p.v, omega = p.omega, f = p.f, torque = p.torque;
    const auto mass = p.mass, radius = p.radius;
    const auto flag = p.flag;
    const double dtf = 0.5 * dt, dtv = dt, dtfrotate = dtf / 0.4;
    Kokkos::parallel_for(label, Kokkos::RangePolicy<Space>(0, p.n), KOKKOS_LAMBDA(int i) {
      if (flag(i) == Frozen) return;
      const double dtfm = dtf / mass(i);
      for (int d = 0; d < 3; ++d) v(i, d) += dtfm * f(i, d);
      if (Drift)
        for (int d = 0; d < 3; ++d) x(i, d) += dtv * v(i, d);
      if (Rotate) {
        const double dtirotate = dtfrotate / (radius(i) * radius(i) * mass(i));
        for (int d = 0; d < 3; ++d) omega(i, d) += dtirotate * torque(i, d);
      }
    });
    Kokkos::Profiling::popRegion();
  }
};

}  // namespace repose
