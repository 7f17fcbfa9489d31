#pragma once
// Repose's files in LAMMPS' text formats, so that a state can be continued in LAMMPS or LIGGGHTS
// and a trajectory looked at in OVITO or VMD (or recomputed with LAMMPS' rerun). Ids are global
// ids plus one, type 1 flowing and 2 frozen, as in core/LammpsData.hpp. Both files are written
// atomically.
#include <string>

namespace repose {

struct ExportSummary {
  int atoms = 0, frozen = 0, frames = 0;
  bool has_floor = false;
  double floor_z = 0;
  long springs = 0;  // tangential springs in the state, which a data file cannot carry
};

// The engine state under group `at` of a checkpoint as a data file (atom_style sphere, with
// velocities and spins). z bounds: 1 below the backstop floor (or the lowest sphere) to 2 above
// the highest sphere.
ExportSummary export_lammps_data(const std::string& checkpoint, const std::string& at, const std::string& path);

// Every particle frame of a run's output (/particles/all) as one dump snapshot:
// ITEM: ATOMS id type radius x y z ix iy iz vx vy vz, x and y wrapped into the periodic box,
// z bounds those of the frame's spheres (LAMMPS' shrink-wrapped "mm").
ExportSummary export_lammps_dump(const std::string& output, const std::string& path);

}  // namespace repose
