#include "core/LammpsExport.hpp"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "core/AtomicFile.hpp"
#include "core/Checkpoint.hpp"
#include "core/Hdf5Reader.hpp"
#include "core/LammpsData.hpp"

namespace repose {

ExportSummary export_lammps_data(const std::string& checkpoint, const std::string& at, const std::string& path) {
  const Scene s = state_scene(checkpoint, at);
  const HostParticles& p = s.particles;
  if (p.n == 0) throw std::runtime_error(checkpoint + " (" + at + "): no particles to export");
  double zmin = p.x(0, 2) - p.radius(0), ztop = p.x(0, 2);
  for (int i = 0; i < p.n; ++i) {
    zmin = std::min(zmin, p.x(i, 2) - p.radius(i));
    ztop = std::max(ztop, p.x(i, 2));
  }
  const double zlo = (s.has_floor ? std::min(zmin, s.floor_z) : zmin) - 1.0;
  write_lammps_data(path, s, zlo, ztop + 2.0,
                    "Repose state from " + checkpoint + " (" + at + "); atom_style sphere; type 1 flowing, 2 frozen" +
                        (s.has_floor ? "; backstop floor at z = " + std::to_string(s.floor_z) : ""));
  ExportSummary out;
  out.atoms = p.n;
  out.frozen = s.n_base;
  out.frames = 1;
  out.has_floor = s.has_floor;
  out.floor_z = s.floor_z;
  out.springs = long(s.history_pairs.size() / 2);
  return out;
}

namespace {

// The box's lower corner, stored beside H5MD's edges (/particles/all/box/lo). Outputs written
// before 2026-12-21 hold only the edges; their chute and gas boxes start at the origin.
std::vector<double> box_lo(const Hdf5Reader& in) {
  const std::string lo = "/particles/all/box/lo";
  return in.has(lo) ? in.doubles(lo) : std::vector<double>{0, 0, 0};
}

}  // namespace

ExportSummary export_lammps_dump(const std::string& output, const std::string& path) {
  const Hdf5Reader in(output);
  const std::string root = "/particles/all";
  if (!in.has(root + "/position/value")) throw std::runtime_error(output + ": no particle frames (/particles/all), not a run's output");
  const std::vector<hsize_t> shape = in.shape(root + "/position/value");
  const std::size_t frames = shape[0], n = shape[1];
  if (n == 0) throw std::runtime_error(output + ": its particle frames hold no particles");
  const auto step = in.integers(root + "/position/step");
  const auto id = in.integers(root + "/id"), species = in.integers(root + "/species");
  const auto radius = in.doubles(root + "/radius"), edges = in.doubles(root + "/box/edges"), lo = box_lo(in);
  ExportSummary out;
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream f(tmp);
    f.precision(17);
    for (std::size_t k = 0; k < frames; ++k) {  // one frame in memory at a time: trajectories can be large
      const auto x = in.doubles(root + "/position/value", long(k)), v = in.doubles(root + "/velocity/value", long(k));
      const auto image = in.integers(root + "/image/value", long(k));
      double zlo = x[2] - radius[0], zhi = x[2] + radius[0];
      for (std::size_t i = 0; i < n; ++i) {
        zlo = std::min(zlo, x[3 * i + 2] - radius[i]);
        zhi = std::max(zhi, x[3 * i + 2] + radius[i]);
      }
      f << "ITEM: TIMESTEP\n" << step[k] << "\nITEM: NUMBER OF ATOMS\n" << n << "\nITEM: BOX BOUNDS pp pp mm\n"
        << lo[0] << " " << lo[0] + edges[0] << "\n" << lo[1] << " " << lo[1] + edges[1] << "\n" << zlo << " " << zhi
        << "\nITEM: ATOMS id type radius x y z ix iy iz vx vy vz\n";
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t r = 3 * i;
        f << id[i] + 1 << " " << (species[i] == 0 ? 1 : 2) << " " << radius[i] << " " << x[r] << " " << x[r + 1] << " " << x[r + 2]
          << " " << image[r] << " " << image[r + 1] << " " << image[r + 2] << " " << v[r] << " " << v[r + 1] << " " << v[r + 2] << "\n";
      }
    }
    if (!f.flush()) throw std::runtime_error(path + ": write failed");
  });
  out.atoms = int(n);
  for (auto s : species) out.frozen += s != 0;
  out.frames = int(frames);
  return out;
}

}  // namespace repose
