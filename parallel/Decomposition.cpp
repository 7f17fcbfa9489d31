#include "parallel/Decomposition.hpp"

#include <sstream>
#include <stdexcept>

namespace repose {

std::array<int, 2> choose_grid(int ranks, double lx, double ly, double range) {
  std::array<int, 2> best{0, 0};
  double best_halo = 0;
  for (int px = 1; px <= ranks; ++px) {
    if (ranks % px) continue;
    const int py = ranks / px;
    if (lx / px < range || ly / py < range) continue;
    const double halo = lx / px + ly / py;
    if (best[0] == 0 || halo < best_halo) { best = {px, py}; best_halo = halo; }
  }
  return best;
}

Decomposition Decomposition::create(MPI_Comm comm, const Box& box, std::array<int, 2> requested) {
  Decomposition d;
  d.comm = comm;
  MPI_Comm_rank(comm, &d.rank);
  MPI_Comm_size(comm, &d.size);
  if (requested[0] == 0 && requested[1] == 0) requested = choose_grid(d.size, box.length(0), box.length(1), 0.0);
  if (requested[0] < 1 || requested[1] < 1 || requested[0] * requested[1] != d.size)
    throw std::invalid_argument("decomposition grid " + std::to_string(requested[0]) + " x " + std::to_string(requested[1]) +
                                " does not multiply to the " + std::to_string(d.size) + " MPI ranks");
  for (int a = 0; a < 2; ++a) {
    d.dims[a] = requested[a];
    d.length[a] = box.length(a);
    for (int k = 0; k < d.dims[a]; ++k) d.bounds[a].push_back(box.lo[a] + box.length(a) * k / d.dims[a]);
    d.bounds[a].push_back(box.hi[a]);
  }
  d.coord[0] = d.rank % d.dims[0];
  d.coord[1] = d.rank / d.dims[0];
  for (int a = 0; a < 2; ++a) {
    d.lo[a] = d.bounds[a][d.coord[a]];
    d.hi[a] = d.bounds[a][d.coord[a] + 1];
    for (int side = 0; side < 2; ++side) {
      int c[2] = {d.coord[0], d.coord[1]};
      c[a] = (c[a] + (side ? 1 : -1) + d.dims[a]) % d.dims[a];
      d.neighbor[a][side] = d.rank_of(c[0], c[1]);
    }
  }
  return d;
}

void Decomposition::check_range(double range) const {
  for (int a = 0; a < 2; ++a) {
    const double width = length[a] / dims[a];
    if (width < range) {
      std::ostringstream m;
      m << "domain decomposition " << dims[0] << " x " << dims[1] << ": subdomains are " << width << " wide in "
        << "xy"[a] << ", below the interaction range plus skin " << range << ". Cure: fewer ranks along "
        << "xy"[a] << " (parallel.px, parallel.py), a wider box, or a smaller run.skin.";
      throw std::invalid_argument(m.str());
    }
  }
}

int Decomposition::slab(int d, double x) const {
  int k = dims[d] - 1;
  while (k > 0 && x < bounds[d][k]) --k;
  return k;
}

std::string Decomposition::describe() const {
  std::ostringstream s;
  s << size << " MPI rank" << (size > 1 ? "s" : "") << ", grid " << dims[0] << " x " << dims[1] << " in x, y";
  return s.str();
}

}  // namespace repose
