#pragma once
// The chute scene of the paper: a rough base of frozen spheres cut from a random dense packing,
// and N flowing spheres filled above it on a jittered lattice, without overlaps, then let go.
// Reproducible from the seed (the engine is deterministic for any thread count).
//
// How the base is built (docs/physics.md has the whole recipe): a bed about 4 base diameters deep
// is poured under vertical gravity onto a flat wall in a periodic patch of at most 20 x 10 and
// settled with the paper's friction; the frozen base keeps the spheres whose centres lie within a
// band of 2.4 base radii below the highest centre (MercuryDPM's ChuteBottom recipe). Larger boxes
// tile the patch (an integer number of times in x and y), so the large scene costs what the small does.
// A flat backstop wall sits at the bottom of the band (ChuteSpec::floor).
#include <cstdint>
#include <functional>
#include <string>

#include <vector>

#include "core/Box.hpp"
#include "core/Particles.hpp"
#include "physics/PlaneWall.hpp"

namespace repose {

struct ChuteSpec {
  double lx = 20.0, ly = 10.0;
  int n_flowing = 8000;
  double radius_min = 0.5, radius_max = 0.5;  // flowing radii, uniform in [min, max]
  double density = 6.0 / 3.14159265358979323846;  // m = 1 for d = 1
  double base_ratio = 1.0;   // base sphere diameter / mean flowing diameter
  double base_band = 2.4;    // kept band below the top of the poured bed, in base radii
  double fill_spacing = 1.05; // lattice spacing of the initial fill, in largest diameters
  double initial_speed = 0.1; // random initial velocity components in [-s, s]
  // A flat wall (the flowing contact law) at the bottom of the base band, so that a sphere that
  // finds a hole in the one-layer base stops there instead of falling forever.
  bool floor = true;
  std::uint64_t seed = 1;
};

struct Scene {
  Box box;
  HostParticles particles;
  int n_base = 0;
  double base_top = 0;  // highest base centre
  bool has_floor = false;
  double floor_z = 0;   // height of the backstop wall, when has_floor
  bool has_ceiling = false;
  double ceiling_z = 0; // a flat lid facing down (a gas between two walls), when has_ceiling
  // Springs the scene starts with (kind = "state": those of the run it was taken from), in
  // EngineState's layout: (gid, partner gid) pairs, their springs, the wall springs per particle.
  // Empty: every spring starts at zero.
  std::vector<std::int64_t> history_pairs;
  std::vector<double> history_shear, wall_shear;
  bool carries_springs() const { return !history_pairs.empty() || !wall_shear.empty(); }

  // The floor as a wall for an EngineSetup (none when !has_floor).
  std::vector<PlaneWall> walls(const ContactParams& params) const;
};

// Builds the base alone (frozen spheres, gids 0 .. n_base-1).
Scene build_chute_base(const ChuteSpec& spec, const std::function<void(const std::string&)>& log = {});
// Base plus flowing spheres (gids n_base ..).
Scene build_chute(const ChuteSpec& spec, const std::function<void(const std::string&)>& log = {});

// Mass of a sphere, with LAMMPS' operation order (atom_style sphere), so both codes agree bitwise.
inline double sphere_mass(double radius, double density) {
  return 4.0 * 3.14159265358979323846 / 3.0 * radius * radius * radius * density;
}

}  // namespace repose
