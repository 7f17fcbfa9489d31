#include "core/GasScene.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "physics/Restitution.hpp"
#include "core/NumberText.hpp"

namespace repose {

Gas build_gas(const GasSpec& spec) {
  if (!(spec.phi > 0 && spec.phi < 0.7)) throw std::invalid_argument("gas: phi must lie in (0, 0.7), not " + number_text(spec.phi));
  const int k = spec.cells, n = 4 * k * k * k;
  const double length = std::cbrt(n * pi / (6.0 * spec.phi)), a = length / k;
  Gas gas;
  for (int d = 0; d < 3; ++d) { gas.box.lo[d] = 0; gas.box.hi[d] = length; }
  HostParticles& p = gas.particles;
  p.resize(n);
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double basis[4][3] = {{0.25, 0.25, 0.25}, {0.75, 0.75, 0.25}, {0.75, 0.25, 0.75}, {0.25, 0.75, 0.75}};
  double mean[3] = {0, 0, 0};
  int i = 0;
  for (int x = 0; x < k; ++x)
    for (int y = 0; y < k; ++y)
      for (int z = 0; z < k; ++z)
        for (const auto& b : basis) {
          const int cell[3] = {x, y, z};
          for (int d = 0; d < 3; ++d) {
            p.x(i, d) = (cell[d] + b[d]) * a;
            if (d == 2 && spec.walls) p.x(i, d) = 0.5 + p.x(i, d) * (length - 1.0) / length;
            p.v(i, d) = gauss(rng);
            mean[d] += p.v(i, d) / n;
          }
          p.radius(i) = 0.5;
          p.mass(i) = 1.0;
          p.gid(i) = i;
          p.flag(i) = Flowing;
          ++i;
        }
  double v2 = 0;
  for (int j = 0; j < n; ++j)
    for (int d = 0; d < 3; ++d) { p.v(j, d) -= mean[d]; v2 += p.v(j, d) * p.v(j, d); }
  const double scale = std::sqrt(3.0 * n * spec.temperature / v2);
  for (int j = 0; j < n; ++j)
    for (int d = 0; d < 3; ++d) p.v(j, d) *= scale;
  return gas;
}

}  // namespace repose
