#pragma once
// Everything an engine needs besides the particles: box, gravity, contact law and its parameters,
// walls, time step and neighbour skin. Filled from the run configuration (core/Config.hpp).
#include <mpi.h>

#include <array>
#include <string>
#include <vector>

#include "core/Box.hpp"
#include "physics/ContactParams.hpp"
#include "physics/Gravity.hpp"
#include "physics/HardSphereCollision.hpp"
#include "physics/PlaneWall.hpp"

namespace repose {

// Domain decomposition over MPI (parallel/): comm = MPI_COMM_NULL (the default) runs the whole
// box in this process; otherwise the ranks of comm share it on a grid (px, py), {0, 0} = chosen
// from the rank count and the box.
struct ParallelSetup {
  MPI_Comm comm = MPI_COMM_NULL;
  std::array<int, 2> grid{0, 0};
};

// The event-driven engine's model (EngineSetup::engine = "event_driven", and the hard phase of
// "hybrid"): the collision rule, periodicity in z (a homogeneous gas), and the window over which
// collisions count as contacts for the analysis stage (z(t), P(f), the contact network): a pair
// that collided in the last contact_window before a sample is a contact, its force the impulses
// it exchanged in the window divided by the window.
struct EventDrivenSetup {
  HardSphereRule rule;
  bool periodic_z = false;
  double contact_window = 0.01;
};

// The hybrid (EngineSetup::engine = "hybrid", core/HybridEngine.hpp): which engine starts, and
// the regime monitor. Every check_every steps the monitor measures an expected coordination:
// in the soft phase the mean number of contacts per flowing sphere (z with base contacts), in the
// hard phase the collision rate per sphere times the soft contact time (what z would be with soft
// spheres). Soft to hard when it stays below z_to_hard for `hold` checks in a row; hard to soft
// when it rises above z_to_soft (z_to_soft > z_to_hard: the hysteresis), or at once when the
// event-driven engine detects inelastic collapse.
struct HybridSetup {
  std::string start = "soft";  // "soft" or "event_driven"
  long check_every = 1000;
  double z_to_hard = 0.05, z_to_soft = 0.2;
  int hold = 3;
};

struct EngineSetup {
  std::string engine = "soft";  // "soft" (DEM), "event_driven" (hard spheres), "hybrid" (both, switching)
  EventDrivenSetup event_driven;
  HybridSetup hybrid;
  long start_step = 0;          // the step counter of a fresh start (the hybrid starts engines mid-run)
  Box box;
  Gravity gravity{1.0, 24.0};
  std::string normal_model = "hooke";  // "hooke" or "hertz"
  bool friction = true;                // false: no tangential force, no history, no rotation
  ContactParams params;
  std::vector<PlaneWall> walls;
  double dt = 1.0e-4;
  double skin = 0.1;
  // Drag -c m v on every flowing sphere and -c I omega on its spin [1/tau]; 0 (the default) for
  // physics. Only used to settle prepared packings quickly (like LAMMPS fix viscous).
  double viscous_drag = 0.0;
  int check_every = 100;               // steps between overlap checks (NaN is checked every step)
  int sort_every = 20;                 // neighbour builds between spatial sorts of the particles; 0: never
  // false: the soft-sphere engine books no dissipated energy (its kernel skips the sums, about
  // 15% of its time); the trajectory is the same bit for bit, the log's ledger column says "off".
  bool energy_ledger = true;
  ParallelSetup parallel;
};

// One line of thermodynamic output and the energy ledger (flowing particles only).
struct Thermo {
  long step = 0;
  double time = 0;
  int n_flowing = 0;
  double ke_trans = 0, ke_rot = 0, pe_grav = 0, elastic = 0;
  double diss_normal = 0, diss_tangential = 0, diss_sliding = 0;
  double z_flowing = 0, z_all = 0, sliding_fraction = 0, max_overlap = 0;
  double vx = 0, vy = 0, vz = 0;  // the flowing spheres' centre-of-mass velocity (momentum / mass)
  int hard = 0;  // 1 when the event-driven engine ran (engine "event_driven", the hybrid's hard phase)
  double total() const {
    return ke_trans + ke_rot + pe_grav + elastic + diss_normal + diss_tangential + diss_sliding;
  }
};

}  // namespace repose
