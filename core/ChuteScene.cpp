#include "core/ChuteScene.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/ExecutionSpaces.hpp"
#include "core/SoftSphereEngine.hpp"
#include "core/NumberText.hpp"

namespace repose {

namespace {

struct Sphere {
  double x[3], v[3], r;
  bool frozen;
};

HostParticles to_particles(const std::vector<Sphere>& s, double density, std::int64_t first_gid) {
  HostParticles p(int(s.size()));
  for (int i = 0; i < p.n; ++i) {
    for (int d = 0; d < 3; ++d) { p.x(i, d) = s[i].x[d]; p.v(i, d) = s[i].v[d]; }
    p.radius(i) = s[i].r;
    p.mass(i) = sphere_mass(s[i].r, density);
    p.gid(i) = first_gid + i;
    p.flag(i) = s[i].frozen ? Frozen : Flowing;
  }
  return p;
}

// Spheres on a jittered simple-cubic lattice filling [0,lx) x [0,ly) upward from z0.
std::vector<Sphere> lattice_fill(int n, double lx, double ly, double z0, double spacing, double rmin,
                                 double rmax, double speed, std::mt19937_64& rng) {
  const int nx = int(lx / spacing), ny = int(ly / spacing);
  if (nx < 1 || ny < 1) throw std::invalid_argument("chute: box smaller than one particle spacing");
  const double sx = lx / nx, sy = ly / ny;
  const double jitter = 0.5 * (std::min(sx, sy) - 2 * rmax) * 0.9;
  std::uniform_real_distribution<double> u(-1.0, 1.0), rad(rmin, rmax);
  std::vector<Sphere> out;
  out.reserve(n);
  for (int k = 0; int(out.size()) < n; ++k)
    for (int j = 0; j < ny && int(out.size()) < n; ++j)
      for (int i = 0; i < nx && int(out.size()) < n; ++i) {
        Sphere s{};
        s.x[0] = (i + 0.5) * sx + jitter * u(rng);
        s.x[1] = (j + 0.5) * sy + jitter * u(rng);
        s.x[2] = z0 + (k + 0.5) * spacing;
        for (double& c : s.v) c = speed * u(rng);
        s.r = rad(rng);
        s.frozen = false;
        out.push_back(s);
      }
  return out;
}

// Base sphere radius: base_ratio times the mean flowing radius.
double base_radius(const ChuteSpec& spec) { return 0.5 * (spec.radius_min + spec.radius_max) * spec.base_ratio; }

}  // namespace

std::vector<PlaneWall> Scene::walls(const ContactParams& params) const {
  std::vector<PlaneWall> out;
  if (has_floor) {
    PlaneWall w;
    w.point = {0, 0, floor_z};
    w.params = params;
    out.push_back(w);
  }
  if (has_ceiling) {
    PlaneWall w;
    w.point = {0, 0, ceiling_z};
    w.normal = {0, 0, -1};
    w.params = params;
    out.push_back(w);
  }
  return out;
}

Scene build_chute_base(const ChuteSpec& spec, const std::function<void(const std::string&)>& log) {
  const double rb = base_radius(spec);
  const int tx = int(std::ceil(spec.lx / 20.0 - 1e-9)), ty = int(std::ceil(spec.ly / 10.0 - 1e-9));
  const double px = spec.lx / tx, py = spec.ly / ty;
  std::mt19937_64 rng(spec.seed);
  // Pour a bed about 5 base diameters deep onto a flat frictional floor.
  // A loose jittered lattice with random velocities, so the bed falls into a random arrangement.
  const double spacing = 2.0 * rb * 1.1;
  const int per_layer = int(px / spacing) * int(py / spacing);
  const int n_bed = per_layer * 5;
  std::vector<Sphere> bed = lattice_fill(n_bed, px, py, 0.0, spacing, rb, rb, 0.5, rng);
  EngineSetup setup;
  setup.box.hi[0] = px; setup.box.hi[1] = py;
  setup.gravity = {1.0, 0.0};
  // Softer, strongly damped contacts and a viscous drag on every sphere (translation and spin) settle
  // the bed quickly; only its geometry is kept.
  setup.params.kn = 2.0e4; setup.params.kt = 2.0 / 7.0 * 2.0e4;
  setup.params.gamma_n = 200.0; setup.params.gamma_t = 100.0;
  setup.viscous_drag = 2.0;
  setup.dt = 2.0e-4;
  PlaneWall floor; floor.params = setup.params;
  setup.walls.push_back(floor);
  HostParticles p = to_particles(bed, spec.density, 0);
  // The engine make_engine() would pick (Hooke, friction, a wall), named here so that the scene
  // builder does not pull in every engine (the GPU check builds it with the soft engine alone).
  SoftSphereEngine<DefaultSpace, HookeHistory, true> engine(setup, p, {});
  // Poured: kinetic energy per sphere below 1e-3 m g d (r.m.s. speed ~0.05 sqrt(g d)), after at
  // least 2 tau and at most 8 tau. The bed is then disordered and dense (it only compacts slowly
  // further); its top band is frozen as it is.
  for (int block = 0; block < 40; ++block) {
    engine.run(1000);
    const Thermo t = engine.thermo();
    if (block >= 10 && t.ke_trans / t.n_flowing < 1e-3) break;
  }
  const HostParticles settled = engine.host_state();
  double ztop = -1e300;
  for (int i = 0; i < settled.n; ++i) ztop = std::max(ztop, settled.x(i, 2));
  const double zcut = ztop - spec.base_band * rb;
  std::vector<Sphere> base;
  for (int i = 0; i < settled.n; ++i) {
    if (settled.x(i, 2) < zcut) continue;
    for (int a = 0; a < tx; ++a)
      for (int b = 0; b < ty; ++b) {
        Sphere s{};
        s.x[0] = settled.x(i, 0) + a * px;
        s.x[1] = settled.x(i, 1) + b * py;
        s.x[2] = settled.x(i, 2) - ztop;  // the highest base centre sits at z = 0
        s.r = rb;
        s.frozen = true;
        base.push_back(s);
      }
  }
  Scene scene;
  scene.box.hi[0] = spec.lx; scene.box.hi[1] = spec.ly;
  scene.particles = to_particles(base, spec.density, 0);
  scene.n_base = int(base.size());
  scene.base_top = 0.0;
  scene.has_floor = spec.floor;
  scene.floor_z = -spec.base_band * rb - rb;  // a base-sphere radius below the lowest kept centre
  if (log)
    log("chute base: " + std::to_string(scene.n_base) + " frozen spheres of diameter " + number_text(2 * rb) +
        ", cut from a poured bed of " + std::to_string(n_bed) + " (patch " + number_text(px) + " x " +
        number_text(py) + ", tiled " + std::to_string(tx) + " x " + std::to_string(ty) + ", seed " +
        std::to_string(spec.seed) + ")");
  return scene;
}

Scene build_chute(const ChuteSpec& spec, const std::function<void(const std::string&)>& log) {
  if (spec.radius_min <= 0 || spec.radius_max < spec.radius_min)
    throw std::invalid_argument("chute: need 0 < radius_min <= radius_max");
  Scene scene = build_chute_base(spec, log);
  std::mt19937_64 rng(spec.seed ^ 0x9e3779b97f4a7c15ULL);
  const double spacing = 2.0 * spec.radius_max * spec.fill_spacing;
  const double rb = base_radius(spec);
  const std::vector<Sphere> flow = lattice_fill(spec.n_flowing, spec.lx, spec.ly, rb + spec.radius_max * 0.5,
                                                spacing, spec.radius_min, spec.radius_max, spec.initial_speed, rng);
  const HostParticles fp = to_particles(flow, spec.density, scene.n_base);
  HostParticles all(scene.n_base + fp.n);
  auto copy_rows = [&](const HostParticles& src, int offset) {
    for (int i = 0; i < src.n; ++i) {
      for (int d = 0; d < 3; ++d) { all.x(offset + i, d) = src.x(i, d); all.v(offset + i, d) = src.v(i, d); }
      all.radius(offset + i) = src.radius(i); all.mass(offset + i) = src.mass(i);
      all.gid(offset + i) = src.gid(i); all.flag(offset + i) = src.flag(i);
    }
  };
  copy_rows(scene.particles, 0);
  copy_rows(fp, scene.n_base);
  scene.particles = all;
  if (log)
    log("chute fill: " + std::to_string(spec.n_flowing) + " flowing spheres, radii in [" +
        number_text(spec.radius_min) + ", " + number_text(spec.radius_max) + "], lattice spacing " +
        number_text(spacing));
  return scene;
}

}  // namespace repose
