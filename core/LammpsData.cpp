#include "core/LammpsData.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/AtomicFile.hpp"

namespace repose {

namespace {

[[noreturn]] void fail(const std::string& path, int line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

std::string strip_comment(const std::string& s) {
  const auto h = s.find('#');
  return h == std::string::npos ? s : s.substr(0, h);
}

bool blank(const std::string& s) { return s.find_first_not_of(" \t\r") == std::string::npos; }

}  // namespace

Scene read_lammps_data(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open LAMMPS data file");
  std::string line;
  int lineno = 1;
  std::getline(in, line);  // title
  long natoms = -1;
  Scene scene;
  struct Row { int type; double diam, dens, x[3], v[3] = {0, 0, 0}, w[3] = {0, 0, 0}; int img[2] = {0, 0}; };
  std::map<long, Row> rows;
  std::string section;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string body = strip_comment(line);
    if (blank(body)) continue;
    std::istringstream s(body);
    std::string first;
    std::istringstream(body) >> first;
    if (first == "Atoms" || first == "Velocities") { section = first; continue; }
    if (std::isalpha(static_cast<unsigned char>(first[0])))
      fail(path, lineno, "section '" + first + "' is not supported (atom_style sphere files have Atoms and Velocities)");
    if (section.empty()) {  // header: "N atoms", "N atom types", "lo hi xlo xhi", ...
      double a, b;
      std::string w1, w2;
      if (!(s >> a >> w1)) fail(path, lineno, "cannot read header line '" + body + "'");
      if (w1 == "atoms") { natoms = long(a); continue; }
      if (w1 == "atom") continue;
      std::istringstream t(body);
      if (!(t >> a >> b >> w1 >> w2) || w1.size() != 3 || w1.substr(1) != "lo" || w1[0] < 'x' || w1[0] > 'z')
        fail(path, lineno, "unknown header line '" + body + "'");
      const int d = w1[0] - 'x';
      if (d < 2) { scene.box.lo[d] = a; scene.box.hi[d] = b; }
      continue;
    }
    long id;
    if (!(s >> id)) fail(path, lineno, "expected an atom id");
    if (section == "Atoms") {
      Row r;
      if (!(s >> r.type >> r.diam >> r.dens >> r.x[0] >> r.x[1] >> r.x[2]))
        fail(path, lineno, "Atoms line needs: id type diameter density x y z (atom_style sphere)");
      int ix = 0, iy = 0, iz = 0;
      if (s >> ix >> iy >> iz) { r.img[0] = ix; r.img[1] = iy; }
      if (r.type != 1 && r.type != 2) fail(path, lineno, "atom type must be 1 (flowing) or 2 (frozen)");
      if (!(r.diam > 0) || !(r.dens > 0)) fail(path, lineno, "diameter and density must be positive");
      if (!rows.emplace(id, r).second) fail(path, lineno, "duplicate atom id " + std::to_string(id));
    } else {
      auto it = rows.find(id);
      if (it == rows.end()) fail(path, lineno, "velocity for unknown atom id " + std::to_string(id));
      Row& r = it->second;
      if (!(s >> r.v[0] >> r.v[1] >> r.v[2] >> r.w[0] >> r.w[1] >> r.w[2]))
        fail(path, lineno, "Velocities line needs: id vx vy vz wx wy wz");
    }
  }
  if (natoms < 0) fail(path, lineno, "no 'N atoms' header line");
  if (long(rows.size()) != natoms)
    fail(path, lineno, "header says " + std::to_string(natoms) + " atoms, Atoms section has " + std::to_string(rows.size()));
  HostParticles p(int(rows.size()));
  int i = 0;
  for (const auto& [id, r] : rows) {
    for (int d = 0; d < 3; ++d) { p.x(i, d) = r.x[d]; p.v(i, d) = r.v[d]; p.omega(i, d) = r.w[d]; }
    p.image(i, 0) = r.img[0]; p.image(i, 1) = r.img[1];
    p.radius(i) = 0.5 * r.diam;
    p.mass(i) = sphere_mass(0.5 * r.diam, r.dens);
    p.gid(i) = id - 1;
    p.flag(i) = r.type == 2 ? Frozen : Flowing;
    if (r.type == 2) ++scene.n_base;
    ++i;
  }
  scene.particles = p;
  return scene;
}

void write_lammps_data(const std::string& path, const Scene& scene, double zlo, double zhi, const std::string& title) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    const HostParticles& p = scene.particles;
    out << title << "\n\n"
        << p.n << " atoms\n2 atom types\n\n" << std::setprecision(17)
        << scene.box.lo[0] << " " << scene.box.hi[0] << " xlo xhi\n"
        << scene.box.lo[1] << " " << scene.box.hi[1] << " ylo yhi\n"
        << zlo << " " << zhi << " zlo zhi\n\nAtoms # sphere\n\n";
    for (int i = 0; i < p.n; ++i) {
      const double r = p.radius(i);
      const double dens = p.mass(i) / (4.0 / 3.0 * 3.14159265358979323846 * r * r * r);
      out << p.gid(i) + 1 << " " << (p.flag(i) == Frozen ? 2 : 1) << " " << 2 * r << " " << dens << " "
          << p.x(i, 0) << " " << p.x(i, 1) << " " << p.x(i, 2) << " " << p.image(i, 0) << " " << p.image(i, 1) << " 0\n";
    }
    out << "\nVelocities\n\n";
    for (int i = 0; i < p.n; ++i)
      out << p.gid(i) + 1 << " " << p.v(i, 0) << " " << p.v(i, 1) << " " << p.v(i, 2) << " " << p.omega(i, 0)
          << " " << p.omega(i, 1) << " " << p.omega(i, 2) << "\n";
    if (!out.flush()) throw std::runtime_error(path + ": write failed");
  });
}

}  // namespace repose
