#include "core/SceneEdits.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "core/ContactLoop.hpp"

namespace repose {

namespace {

// Image counts restart at zero: unwrapped positions are those of the new box from here on.
HostParticles tiled_particles(const HostParticles& in, const Box& box, int kx, int ky, std::int64_t stride) {
  const double lx = box.length(0), ly = box.length(1);
  HostParticles out(in.n * kx * ky);
  int row = 0;
  for (int a = 0; a < kx; ++a)
    for (int b = 0; b < ky; ++b)
      for (int i = 0; i < in.n; ++i, ++row) {
        const double shift[3] = {a * lx, b * ly, 0.0};
        for (int d = 0; d < 3; ++d) {
          out.x(row, d) = in.x(i, d) + shift[d];
          out.x_build(row, d) = in.x_build(i, d) + shift[d];
          out.v(row, d) = in.v(i, d);
          out.omega(row, d) = in.omega(i, d);
          out.f(row, d) = in.f(i, d);
          out.torque(row, d) = in.torque(i, d);
        }
        out.radius(row) = in.radius(i);
        out.mass(row) = in.mass(i);
        out.flag(row) = in.flag(i);
        out.gid(row) = in.gid(i) + (a * ky + b) * stride;
      }
  return out;
}

// The springs of copy (a, b): a pair is a neighbour pair at the last build's positions, so the
// image of its partner seen from the first particle is the nearest one there.
void tile_history(Scene& s, int kx, int ky, std::int64_t stride) {
  const HostParticles& p = s.particles;
  std::unordered_map<std::int64_t, int> row;
  for (int i = 0; i < p.n; ++i) row[p.gid(i)] = i;
  const double len[2] = {s.box.length(0), s.box.length(1)};
  const int k[2] = {kx, ky};
  std::vector<std::int64_t> pairs;
  std::vector<double> shear;
  pairs.reserve(s.history_pairs.size() * kx * ky);
  shear.reserve(s.history_shear.size() * kx * ky);
  for (std::size_t e = 0; 2 * e < s.history_pairs.size(); ++e) {
    const auto ia = row.find(s.history_pairs[2 * e]), ib = row.find(s.history_pairs[2 * e + 1]);
    if (ia == row.end() || ib == row.end())
      throw std::runtime_error("replicate: a carried spring names a particle the scene does not have (gid " +
                               std::to_string(s.history_pairs[2 * e + (ia == row.end() ? 0 : 1)]) + ")");
    int image[2];
    for (int d = 0; d < 2; ++d)
      image[d] = int(std::lround((p.x_build(ib->second, d) - p.x_build(ia->second, d)) / len[d]));
    for (int a = 0; a < kx; ++a)
      for (int b = 0; b < ky; ++b) {
        const int copy[2] = {a, b};
        int partner[2];
        for (int d = 0; d < 2; ++d) partner[d] = ((copy[d] - image[d]) % k[d] + k[d]) % k[d];
        const std::int64_t ga = s.history_pairs[2 * e], gb = s.history_pairs[2 * e + 1];
        const std::int64_t na = ga + (a * ky + b) * stride, nb = gb + (partner[0] * ky + partner[1]) * stride;
        pairs.push_back(na);
        pairs.push_back(nb);
        // A spring is the displacement of the pair's lower gid relative to its higher one
        // (core/ContactLoop.hpp): where the copies' gids order the pair the other way, it flips.
        const double sign = (ga < gb) == (na < nb) ? 1.0 : -1.0;
        for (int d = 0; d < 3; ++d) shear.push_back(sign * s.history_shear[3 * e + d]);
      }
  }
  s.history_pairs.swap(pairs);
  s.history_shear.swap(shear);
}

}  // namespace

void replicate(Scene& s, int kx, int ky) {
  if (kx < 1 || ky < 1) throw std::invalid_argument("replicate: the copy counts must be at least 1");
  if (kx * ky == 1) return;
  std::int64_t max_gid = 0;
  for (int i = 0; i < s.particles.n; ++i) max_gid = std::max(max_gid, s.particles.gid(i));
  const std::int64_t stride = max_gid + 1;
  tile_history(s, kx, ky, stride);
  if (!s.wall_shear.empty()) {  // per particle, in row order: repeats with the rows
    std::vector<double> w;
    w.reserve(s.wall_shear.size() * kx * ky);
    for (int c = 0; c < kx * ky; ++c) w.insert(w.end(), s.wall_shear.begin(), s.wall_shear.end());
    s.wall_shear.swap(w);
  }
  s.particles = tiled_particles(s.particles, s.box, kx, ky, stride);
  s.n_base *= kx * ky;
  s.box.hi[0] = s.box.lo[0] + kx * s.box.length(0);
  s.box.hi[1] = s.box.lo[1] + ky * s.box.length(1);
}

void add_velocity_noise(HostParticles& p, double amplitude, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (int i = 0; i < p.n; ++i)
    if (p.flag(i) != Frozen)
      for (int d = 0; d < 3; ++d) p.v(i, d) += u(rng);
}

EngineState start_state(const Scene& s, long step) {
  EngineState st;
  st.particles = s.particles;
  st.step = step;
  const std::size_t n = std::size_t(s.particles.n);
  st.dissipated.assign(3 * n, 0.0);
  st.elastic.assign(2 * n, 0.0);
  st.contacts.assign(3 * n, 0.0);
  st.max_overlap.assign(n, 0.0);
  st.wall_shear = s.wall_shear.empty() ? std::vector<double>(n * max_walls * 3, 0.0) : s.wall_shear;
  st.history_pairs = s.history_pairs;
  st.history_shear = s.history_shear;
  st.forces_current = false;
  return st;
}

}  // namespace repose
