#pragma once
// The Cartesian decomposition of the box into rank subdomains: a px x py grid of slabs in x and y
// (z is not cut: the chute's height is small and its top is free). Chosen from the rank count and
// the box (smallest halo) or given explicitly; a subdomain thinner than the interaction range is
// refused, because ghosts travel one hop per direction.
#include <mpi.h>

#include <array>
#include <string>
#include <vector>

#include "core/Box.hpp"

namespace repose {

struct Decomposition {
  MPI_Comm comm = MPI_COMM_WORLD;
  int rank = 0, size = 1;
  int dims[2] = {1, 1};
  int coord[2] = {0, 0};
  int neighbor[2][2] = {{0, 0}, {0, 0}};  // [axis][0: lower side, 1: upper side], periodic
  double lo[2] = {0, 0}, hi[2] = {0, 0};  // this rank's subdomain
  double length[2] = {0, 0};              // the box
  std::vector<double> bounds[2];          // bounds[d][k]: lower edge of slab k; bounds[d][dims[d]] = box.hi

  // requested = {0, 0}: choose; otherwise px * py must equal the rank count.
  static Decomposition create(MPI_Comm comm, const Box& box, std::array<int, 2> requested);

  // Refuses (std::invalid_argument) a subdomain thinner than the interaction range plus skin.
  void check_range(double range) const;

  // The slab along axis d holding coordinate x (x inside the box).
  int slab(int d, double x) const;
  int rank_of(int cx, int cy) const { return cx + dims[0] * cy; }

  std::string describe() const;
};

// The grid px x py = ranks with the smallest halo per subdomain (Lx/px + Ly/py), among those whose
// subdomains are at least `range` wide; {0, 0} when there is none.
std::array<int, 2> choose_grid(int ranks, double lx, double ly, double range);

}  // namespace repose
