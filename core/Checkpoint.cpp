#include "core/Checkpoint.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "core/AtomicFile.hpp"
#include "core/BuildInfo.hpp"
#include "core/CheckpointFile.hpp"

namespace repose {

namespace {

std::vector<double> flat3(const HostParticles::View<double* [3]>& v) {
  std::vector<double> out(3 * v.extent(0));
  for (std::size_t i = 0; i < v.extent(0); ++i)
    for (int d = 0; d < 3; ++d) out[3 * i + d] = v(i, d);
  return out;
}

void unflat3(const Hdf5Reader& in, const std::string& name, const HostParticles::View<double* [3]>& v) {
  const auto x = in.doubles(name);
  if (x.size() != 3 * v.extent(0)) throw std::runtime_error(in.path() + ": " + name + " has the wrong size");
  for (std::size_t i = 0; i < v.extent(0); ++i)
    for (int d = 0; d < 3; ++d) v(i, d) = x[3 * i + d];
}


void write_particles(Hdf5File& out, const std::string& at, const HostParticles& p) {
  const hsize_t n = hsize_t(p.n);
  out.write(at + "/x", flat3(p.x), {n, 3});
  out.write(at + "/v", flat3(p.v), {n, 3});
  out.write(at + "/omega", flat3(p.omega), {n, 3});
  out.write(at + "/f", flat3(p.f), {n, 3});
  out.write(at + "/torque", flat3(p.torque), {n, 3});
  out.write(at + "/x_build", flat3(p.x_build), {n, 3});
  std::vector<std::int64_t> image(2 * n), gid(n), flag(n);
  std::vector<double> radius(n), mass(n);
  for (int i = 0; i < p.n; ++i) {
    image[2 * i] = p.image(i, 0); image[2 * i + 1] = p.image(i, 1);
    gid[i] = p.gid(i); flag[i] = p.flag(i); radius[i] = p.radius(i); mass[i] = p.mass(i);
  }
  out.write(at + "/image", image, {n, 2});
  out.write(at + "/gid", gid, {n});
  out.write(at + "/flag", flag, {n});
  out.write(at + "/radius", radius, {n});
  out.write(at + "/mass", mass, {n});
}

HostParticles read_particles(const Hdf5Reader& in, const std::string& at) {
  const auto gid = in.integers(at + "/gid");
  HostParticles p(int(gid.size()));
  unflat3(in, at + "/x", p.x); unflat3(in, at + "/v", p.v); unflat3(in, at + "/omega", p.omega);
  unflat3(in, at + "/f", p.f); unflat3(in, at + "/torque", p.torque); unflat3(in, at + "/x_build", p.x_build);
  const auto image = in.integers(at + "/image"), flag = in.integers(at + "/flag");
  const auto radius = in.doubles(at + "/radius"), mass = in.doubles(at + "/mass");
  if (image.size() != 2 * gid.size() || flag.size() != gid.size() || radius.size() != gid.size() || mass.size() != gid.size())
    throw std::runtime_error(in.path() + ": the particle arrays disagree in length");
  for (int i = 0; i < p.n; ++i) {
    p.image(i, 0) = int(image[2 * i]); p.image(i, 1) = int(image[2 * i + 1]);
    p.gid(i) = gid[i]; p.flag(i) = std::uint8_t(flag[i]); p.radius(i) = radius[i]; p.mass(i) = mass[i];
  }
  return p;
}

}  // namespace

void keep_geometry(Checkpoint& c, const Scene& s) {
  c.box = s.box;
  c.has_floor = s.has_floor;
  c.floor_z = s.floor_z;
  c.has_ceiling = s.has_ceiling;
  c.ceiling_z = s.ceiling_z;
}

Scene geometry_of(const Checkpoint& c) {
  Scene s;
  s.box = c.box;
  s.has_floor = c.has_floor;
  s.floor_z = c.floor_z;
  s.has_ceiling = c.has_ceiling;
  s.ceiling_z = c.ceiling_z;
  return s;
}

void write_engine_state(Hdf5File& out, const std::string& at, const EngineState& s) {
  write_particles(out, at, s.particles);
  const hsize_t n = hsize_t(s.particles.n);
  out.write(at + "/counters", std::vector<std::int64_t>{s.step, s.builds}, {2});
  out.write(at + "/dissipated", s.dissipated, {n, 3});
  out.write(at + "/elastic", s.elastic, {n, 2});
  out.write(at + "/contacts", s.contacts, {n, 3});
  out.write(at + "/max_overlap", s.max_overlap, {n});
  out.write(at + "/wall_shear", s.wall_shear, {hsize_t(s.wall_shear.size())});
  out.write(at + "/history_pairs", s.history_pairs, {hsize_t(s.history_pairs.size() / 2), 2});
  out.write(at + "/history_shear", s.history_shear, {hsize_t(s.history_shear.size() / 3), 3});
  out.write(at + "/last_collision", s.last_collision, {hsize_t(s.last_collision.size())});
  out.write(at + "/grid", s.grid, {hsize_t(s.grid.size())});
  out.write(at + "/hybrid", s.hybrid, {hsize_t(s.hybrid.size())});
}

EngineState read_engine_state(const Hdf5Reader& in, const std::string& at) {
  EngineState s;
  s.particles = read_particles(in, at);
  const auto counters = in.integers(at + "/counters");
  if (counters.size() != 2) throw std::runtime_error(in.path() + ": " + at + "/counters has the wrong size");
  s.step = counters[0];
  s.builds = int(counters[1]);
  s.dissipated = in.doubles(at + "/dissipated");
  s.elastic = in.doubles(at + "/elastic");
  s.contacts = in.doubles(at + "/contacts");
  s.max_overlap = in.doubles(at + "/max_overlap");
  s.wall_shear = in.doubles(at + "/wall_shear");
  s.history_pairs = in.integers(at + "/history_pairs");
  s.history_shear = in.doubles(at + "/history_shear");
  if (in.has(at + "/last_collision")) s.last_collision = in.doubles(at + "/last_collision");
  if (in.has(at + "/grid")) s.grid = in.doubles(at + "/grid");
  if (in.has(at + "/hybrid")) s.hybrid = in.doubles(at + "/hybrid");
  return s;
}

void write_checkpoint(const std::string& path, const Checkpoint& c, const std::function<void(Hdf5File&)>& extra) {
  write_atomically(path, [&](const std::string& tmp) {
    Hdf5File out(tmp, checkpoint_userblock);
    write_engine_state(out, "/engine", c.state);
    std::vector<double> rows;
    for (const auto& r : c.thermo) rows.insert(rows.end(), r.begin(), r.end());
    out.write("/thermo_rows", rows, {hsize_t(c.thermo.size()), hsize_t(c.thermo.empty() ? 0 : c.thermo[0].size())});
    out.write("/scene/box", std::vector<double>{c.box.lo[0], c.box.lo[1], c.box.lo[2], c.box.hi[0], c.box.hi[1], c.box.hi[2]}, {2, 3});
    out.write("/scene/floor", std::vector<double>{c.has_floor ? 1.0 : 0.0, c.floor_z, c.has_ceiling ? 1.0 : 0.0, c.ceiling_z}, {4});
    if (extra) extra(out);
    out.attribute("/", "format", checkpoint_format);
    out.attribute("/", "config", c.config);
    out.attribute("/", "repose_version", build_info().version);
    out.attribute("/", "content_hash", hex64(out.content_hash()));
    out.close();
    seal_checkpoint(tmp);
  });
}

Checkpoint read_checkpoint(const std::string& path) {
  verify_checkpoint(path);
  const Hdf5Reader in(path);
  Checkpoint c;
  c.config = in.attribute("/", "config");
  c.state = read_engine_state(in, "/engine");
  const auto shape = in.shape("/thermo_rows");
  const auto rows = in.doubles("/thermo_rows");
  for (hsize_t r = 0; shape.size() == 2 && r < shape[0]; ++r)
    c.thermo.emplace_back(rows.begin() + r * shape[1], rows.begin() + (r + 1) * shape[1]);
  const auto box = in.doubles("/scene/box"), floor = in.doubles("/scene/floor");
  if (box.size() != 6 || (floor.size() != 2 && floor.size() != 4)) throw std::runtime_error(path + ": /scene has the wrong shape");
  for (int d = 0; d < 3; ++d) { c.box.lo[d] = box[d]; c.box.hi[d] = box[3 + d]; }
  c.has_floor = floor[0] != 0;
  c.floor_z = floor[1];
  c.has_ceiling = floor.size() == 4 && floor[2] != 0;  // (checkpoints before the gas scene had no lid)
  c.ceiling_z = floor.size() == 4 ? floor[3] : 0.0;
  return c;
}

Scene state_scene(const std::string& path, const std::string& at) {
  const Checkpoint ck = read_checkpoint(path);
  const Hdf5Reader in(path);
  if (!in.has(at + "/x"))
    throw MissingStateGroup(path + " holds no engine state '" + at + "' (a run's checkpoint has '/engine'; a sweep's also '/sweep_progress/flowing')");
  EngineState st = at == "/engine" ? ck.state : read_engine_state(in, at);
  Scene s = geometry_of(ck);
  s.particles = st.particles;
  for (int i = 0; i < s.particles.n; ++i)
    if (s.particles.flag(i) == Frozen) {
      s.base_top = s.n_base == 0 ? s.particles.x(i, 2) : std::max(s.base_top, s.particles.x(i, 2));
      ++s.n_base;
    }
  s.history_pairs = std::move(st.history_pairs);
  s.history_shear = std::move(st.history_shear);
  s.wall_shear = std::move(st.wall_shear);
  return s;
}

}  // namespace repose
