#pragma once
// Checkpoints: one HDF5 file holding everything an exact continuation needs — the engine state
// (core/EngineState.hpp), the effective configuration, the /thermo rows so far, and whatever the
// caller adds (the analysis stage's correlators). Written atomically (temporary file, fsync,
// rename), so a kill at any moment leaves the previous checkpoint intact; a content hash over
// every dataset makes a corrupt or truncated file fail to load with a message, never load wrong.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/Box.hpp"
#include "core/ChuteScene.hpp"
#include "core/EngineState.hpp"
#include "core/Hdf5File.hpp"
#include "core/Hdf5Reader.hpp"

namespace repose {

struct Checkpoint {
  EngineState state;
  Box box;                                  // the scene's geometry: box and backstop floor
  bool has_floor = false;
  double floor_z = 0;
  bool has_ceiling = false;
  double ceiling_z = 0;
  std::string config;                       // the effective configuration (TOML) of the run
  std::vector<std::vector<double>> thermo;  // the /thermo rows written so far
};

// The scene's geometry (box, backstop floor, lid) into a checkpoint, and back (no particles).
void keep_geometry(Checkpoint& c, const Scene& s);
Scene geometry_of(const Checkpoint& c);

// One engine state under the group `at` (a checkpoint's own is "/engine"; a sweep keeps more).
void write_engine_state(Hdf5File& out, const std::string& at, const EngineState& s);
EngineState read_engine_state(const Hdf5Reader& in, const std::string& at);

void write_checkpoint(const std::string& path, const Checkpoint& c, const std::function<void(Hdf5File&)>& extra = {});

// Throws std::runtime_error naming the file and what is wrong with it. What the writer's `extra`
// added is read with an Hdf5Reader of the same file.
Checkpoint read_checkpoint(const std::string& path);

// A checkpoint's engine state under group `at` is missing (what() names the file and the groups
// that a run's and a sweep's checkpoints hold).
struct MissingStateGroup : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The scene a checkpoint holds: its geometry, and the particles and tangential springs of the
// engine state under `at` ("/engine"; a sweep's checkpoint also "/sweep_progress/flowing").
Scene state_scene(const std::string& path, const std::string& at = "/engine");

}  // namespace repose
