#pragma once
// LAMMPS data files with atom_style sphere, so that Repose and LAMMPS can start from one
// configuration. Convention: atom type 1 = flowing, type 2 = frozen (the base); ids are the
// global ids plus one. Velocities (with angular velocities) are read and written when present.
// Shear history is not part of the format: a run started from a data file starts its springs at zero.
#include <string>

#include "core/ChuteScene.hpp"

namespace repose {

// Throws std::runtime_error naming the file and line on malformed input.
Scene read_lammps_data(const std::string& path);
// Written atomically (temporary file, then rename). `title` is the file's first line.
void write_lammps_data(const std::string& path, const Scene& scene, double zlo, double zhi,
                       const std::string& title = "Repose configuration (atom_style sphere; type 1 flowing, 2 frozen)");

}  // namespace repose
