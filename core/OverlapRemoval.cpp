#include "core/OverlapRemoval.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <unordered_map>

#include "core/NumericalError.hpp"

namespace repose {

namespace {

constexpr double margin = 1e-12;

// Cells at least one largest diameter wide: n per periodic axis (wrapping), unbounded along an open z.
struct Grid {
  bool periodic[3];
  long long n[3];
  double lo[3], width[3];
  std::unordered_map<long long, std::vector<int>> cells;

  long long coord(double x, int d) const {
    const long long c = (long long)std::floor((x - lo[d]) / width[d]);
    return periodic[d] ? ((c % n[d]) + n[d]) % n[d] : c;
  }
  static long long key(long long x, long long y, long long z) { return (x * 1000003LL + y) * 1000003LL + z; }
  // The distinct cells around (x, y, z).
  std::vector<long long> around(const long long* c) const {
    std::vector<long long> out;
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          long long k[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
          for (int d = 0; d < 3; ++d)
            if (periodic[d]) k[d] = ((k[d] % n[d]) + n[d]) % n[d];
          out.push_back(key(k[0], k[1], k[2]));
        }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
};

double wrapped(double d, double length) { return d - length * std::round(d / length); }

Vec3 separation(const HostParticles& p, int i, int j, const Box& box, bool periodic_z) {
  Vec3 d{p.x(j, 0) - p.x(i, 0), p.x(j, 1) - p.x(i, 1), p.x(j, 2) - p.x(i, 2)};
  d.x = wrapped(d.x, box.length(0));
  d.y = wrapped(d.y, box.length(1));
  if (periodic_z) d.z = wrapped(d.z, box.length(2));
  return d;
}

void move(HostParticles& p, int i, const Vec3& dx, std::vector<double>& moved) {
  p.x(i, 0) += dx.x; p.x(i, 1) += dx.y; p.x(i, 2) += dx.z;
  moved[i] += std::sqrt(norm2(dx));
}

// One sweep over all pairs (cell grid of the largest diameter) and walls; returns the overlaps found.
int sweep(HostParticles& p, const Box& box, bool periodic_z, const std::vector<PlaneWall>& walls,
          std::vector<double>& moved, double& worst) {
  double rmax = 0;
  for (int i = 0; i < p.n; ++i) rmax = std::max(rmax, p.radius(i));
  Grid g;
  for (int d = 0; d < 3; ++d) {
    g.periodic[d] = d < 2 || periodic_z;
    g.lo[d] = box.lo[d];
    g.n[d] = g.periodic[d] ? std::max(1LL, (long long)std::floor(box.length(d) / (2 * rmax))) : 0;
    g.width[d] = g.periodic[d] ? box.length(d) / g.n[d] : 2 * rmax;
  }
  std::vector<std::array<long long, 3>> cell(p.n);
  for (int i = 0; i < p.n; ++i) {
    for (int d = 0; d < 3; ++d) cell[i][d] = g.coord(p.x(i, d), d);
    g.cells[Grid::key(cell[i][0], cell[i][1], cell[i][2])].push_back(i);
  }
  int found = 0;
  for (int i = 0; i < p.n; ++i) {
    for (long long k : g.around(cell[i].data())) {
      auto it = g.cells.find(k);
      if (it == g.cells.end()) continue;
      for (int j : it->second) {
        if (j <= i) continue;
        const bool fi = p.flag(i) == Frozen, fj = p.flag(j) == Frozen;
        if (fi && fj) continue;
        const Vec3 d = separation(p, i, j, box, periodic_z);
        const double sigma = p.radius(i) + p.radius(j), r = std::sqrt(norm2(d));
        if (r >= sigma) continue;
        ++found;
        const double diameter = 2 * std::min(p.radius(i), p.radius(j));
        worst = std::max(worst, (sigma - r) / diameter);
        const Vec3 nhat = r > 0 ? (1.0 / r) * d : Vec3{0, 0, 1};
        const double push = sigma * (1 + margin) - r;
        const double wi = fi ? 0.0 : (fj ? 1.0 : p.mass(j) / (p.mass(i) + p.mass(j)));
        move(p, i, (-wi * push) * nhat, moved);
        move(p, j, ((1 - wi) * push) * nhat, moved);
      }
    }
  }
  for (int i = 0; i < p.n; ++i) {
    if (p.flag(i) == Frozen) continue;
    for (const PlaneWall& w : walls) {
      const Vec3 xi{p.x(i, 0), p.x(i, 1), p.x(i, 2)};
      const double gap = dot(w.normal, xi - w.point) - p.radius(i);
      if (gap >= 0) continue;
      ++found;
      worst = std::max(worst, -gap / (2 * p.radius(i)));
      move(p, i, (-gap + margin * 2 * p.radius(i)) * w.normal, moved);
    }
  }
  return found;
}

}  // namespace

OverlapRemovalReport remove_overlaps(HostParticles& p, const Box& box, bool periodic_z,
                                     const std::vector<PlaneWall>& walls, int max_sweeps) {
  OverlapRemovalReport report;
  std::vector<double> moved(p.n, 0.0);
  for (report.sweeps = 0; report.sweeps < max_sweeps; ++report.sweeps) {
    double worst = 0;
    const int found = sweep(p, box, periodic_z, walls, moved, worst);
    if (report.sweeps == 0) { report.pairs = found; report.max_overlap = worst; }
    if (found == 0) break;
  }
  if (report.sweeps == max_sweeps) {
    std::ostringstream m;
    m << "soft to hard: overlaps remain after " << max_sweeps << " sweeps of separation (the state is too dense for "
      << "hard spheres; cure: switch later, hybrid.z_to_hard lower)";
    throw NumericalError(m.str());
  }
  for (int i = 0; i < p.n; ++i) {
    report.max_displacement = std::max(report.max_displacement, moved[i] / (2 * p.radius(i)));
    for (int d = 0; d < 2; ++d) {  // back into the box, counting the image
      const double shift = std::floor((p.x(i, d) - box.lo[d]) / box.length(d));
      p.x(i, d) -= shift * box.length(d);
      p.image(i, d) += int(shift);
    }
  }
  return report;
}

}  // namespace repose
