#pragma once
// What a soft-sphere engine needs to run on a subdomain of the box: the decomposition, ghosts,
// migration, the neighbour build over owned particles and ghosts, and the global reductions.
// An engine without a Domain runs the whole box in one process with periodic cells.
#include <mpi.h>

#include <Kokkos_Core.hpp>
#include <cmath>
#include <string>

#include "core/NeighborList.hpp"
#include "core/Particles.hpp"
#include "core/StabilityGuard.hpp"
#include "parallel/Decomposition.hpp"
#include "parallel/HaloExchange.hpp"
#include "parallel/Migration.hpp"

namespace repose {

template <class Space>
class Domain {
 public:
  // rmax: the largest radius of the whole scene; skin: the list's skin.
  Domain(const Decomposition& dd, double rmax, double skin) : dd_(dd), rmax_(rmax), range_(2.0 * rmax + skin) {
    dd_.check_range(range_);
  }

  const Decomposition& decomposition() const { return dd_; }
  double range() const { return range_; }

  // Rebuild, part 1 (after the periodic wrap): particles that left move to their new owners.
  void migrate_particles(Particles<Space>& p, ContactStats<Space>& st, NeighborList<Space>& list) {
    if (list.built) timed([&] { migrate(p, st, list, dd_); });
  }

  // Rebuild, part 2 (after any reordering): fresh ghosts, then the list over owned particles and ghosts.
  void build_list(Particles<Space>& p, NeighborList<Space>& list, const Box& box) {
    timed([&] { halo_.build(p, dd_, range_); });
    const double w = range_;
    const BinRegion region{{dd_.lo[0] - w, dd_.lo[1] - w}, {dd_.hi[0] - dd_.lo[0] + 2 * w, dd_.hi[1] - dd_.lo[1] + 2 * w}, false};
    list.build(p, region, halo_.xb, box, rmax_);
  }

  void update_ghosts(const Particles<Space>& p) { timed([&] { halo_.update(p, dd_.comm); }); }

  // Global max of a displacement (never infinite); NaN anywhere gives NaN everywhere.
  double max(double local) const {
    double v = std::isnan(local) ? INFINITY : local;
    MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MAX, dd_.comm);
    return std::isinf(v) ? NAN : v;
  }
  void sum(double* values, int count) const {
    MPI_Allreduce(MPI_IN_PLACE, values, count, MPI_DOUBLE, MPI_SUM, dd_.comm);
  }

  // The worst overlap over all ranks, with its particle (global ids below 2^31 here).
  WorstOverlap worst(const WorstOverlap& local) const {
    struct { double ratio; int gid; } v{local.ratio, int(local.gid)}, out{};
    MPI_Allreduce(&v, &out, 1, MPI_DOUBLE_INT, MPI_MAXLOC, dd_.comm);
    return {out.ratio, out.gid};
  }

  double comm_seconds() const { return comm_seconds_; }

 private:
  template <class F>
  void timed(F&& f) {
    const double t0 = MPI_Wtime();
    f();
    comm_seconds_ += MPI_Wtime() - t0;
  }

  Decomposition dd_;
  double rmax_, range_;
  HaloExchange<Space> halo_;
  double comm_seconds_ = 0;
};

}  // namespace repose
