#pragma once
// The analysis stage's work shared out over MPI ranks. An observer whose cost and memory grow
// with the particles (the MSD and C(t) store, F(t)'s contact lists) keeps only its rank's share of
// them: the flowing particles' ids in ascending order cut into one contiguous block per rank (a
// contact goes with its lower id), every sum taken over the ranks. Each rank's particles (or
// contacts) are routed to the ranks whose blocks hold their ids (route_to_blocks), so no rank
// receives more than its share. The blocks in rank order are the whole id order, so a checkpoint
// holds the blocks concatenated and reads back on any number of ranks.
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace repose {

// The ranks that share a sample. One process: MPI_COMM_SELF, size 1, and no MPI call is made
// (MPI need not be initialised).
struct RankGroup {
  MPI_Comm comm = MPI_COMM_SELF;
  int rank = 0, size = 1;
};

struct IdBlock {
  RankGroup ranks;
  std::int64_t lo = std::numeric_limits<std::int64_t>::min();  // this rank's ids: [lo, hi)
  std::int64_t hi = std::numeric_limits<std::int64_t>::max();
  int first = 0, items = 0, total = 0;  // its flowing particles: numbers first .. first + items - 1 of total

  bool owns(std::int64_t gid) const { return lo <= gid && gid < hi; }

  // All of n items on one process.
  static IdBlock whole(int n) {
    IdBlock b;
    b.items = b.total = n;
    return b;
  }

  // This rank's block of `flowing`, every flowing particle's id in ascending order.
  static IdBlock of(const std::vector<std::int64_t>& flowing, const RankGroup& ranks) {
    IdBlock b;
    b.ranks = ranks;
    const long n = long(flowing.size());
    const long first = n * ranks.rank / ranks.size, end = n * (ranks.rank + 1) / ranks.size;
    const auto id_at = [&](long k) { return k < n ? flowing[std::size_t(k)] : std::numeric_limits<std::int64_t>::max(); };
    if (ranks.rank > 0) b.lo = id_at(first);
    if (ranks.rank < ranks.size - 1) b.hi = id_at(end);
    b.first = int(first);
    b.items = int(end - first);
    b.total = int(n);
    return b;
  }
};

// For an observer's line in the run log: "" on one process.
inline std::string describe_share(const IdBlock& b) {
  return b.ranks.size > 1 ? " (shared out over " + std::to_string(b.ranks.size) + " MPI ranks by particle id)" : "";
}

template <class T>
MPI_Datatype mpi_type();
template <>
inline MPI_Datatype mpi_type<double>() { return MPI_DOUBLE; }
template <>
inline MPI_Datatype mpi_type<std::int64_t>() { return MPI_INT64_T; }

// Sums `v` element by element over the ranks, in place.
template <class T>
void sum_over(std::vector<T>& v, const RankGroup& g) {
  if (g.size > 1) MPI_Allreduce(MPI_IN_PLACE, v.data(), int(v.size()), mpi_type<T>(), MPI_SUM, g.comm);
}

inline double max_over(double x, const RankGroup& g) {
  if (g.size > 1) MPI_Allreduce(MPI_IN_PLACE, &x, 1, MPI_DOUBLE, MPI_MAX, g.comm);
  return x;
}

// Every rank's first id, in rank order (rank 0's the lowest possible): where route_to_blocks sends.
inline std::vector<std::int64_t> block_starts(const IdBlock& b) {
  std::vector<std::int64_t> starts(std::size_t(b.ranks.size), b.lo);
  if (b.ranks.size > 1) MPI_Allgather(&b.lo, 1, MPI_INT64_T, starts.data(), 1, MPI_INT64_T, b.ranks.comm);
  return starts;
}

// Sends each record of `mine` to the rank whose id block holds id_of(record) (starts:
// block_starts) and returns the records this rank receives: by sending rank, each rank's in their
// order in `mine`. Collective; T is copied as bytes.
template <class T, class IdOf>
std::vector<T> route_to_blocks(const std::vector<T>& mine, IdOf id_of, const std::vector<std::int64_t>& starts,
                               const RankGroup& g) {
  if (g.size == 1) return mine;
  const std::size_t ranks = std::size_t(g.size);
  std::vector<int> dest(mine.size()), send_counts(ranks, 0), recv_counts(ranks), send_at(ranks), recv_at(ranks);
  for (std::size_t k = 0; k < mine.size(); ++k) {
    dest[k] = int(std::upper_bound(starts.begin(), starts.end(), id_of(mine[k])) - starts.begin()) - 1;
    ++send_counts[std::size_t(dest[k])];
  }
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, g.comm);
  long long sent = 0, received = 0;
  for (std::size_t r = 0; r < ranks; ++r) {
    send_at[r] = int(sent);
    recv_at[r] = int(received);
    sent += send_counts[r];
    received += recv_counts[r];
  }
  if (received > 2147483647LL) throw std::runtime_error("route: " + std::to_string(received) + " records exceed MPI's int counts");
  std::vector<T> send(mine.size()), out(static_cast<std::size_t>(received));
  std::vector<int> next = send_at;
  for (std::size_t k = 0; k < mine.size(); ++k) send[std::size_t(next[std::size_t(dest[k])]++)] = mine[k];
  MPI_Datatype element;
  MPI_Type_contiguous(int(sizeof(T)), MPI_BYTE, &element);
  MPI_Type_commit(&element);
  MPI_Alltoallv(send.data(), send_counts.data(), send_at.data(), element, out.data(), recv_counts.data(), recv_at.data(),
                element, g.comm);
  MPI_Type_free(&element);
  return out;
}

// Every rank's `mine` concatenated in rank order, on rank 0 (the other ranks get nothing).
// Counted in elements of T, so MPI's int counts limit elements, not bytes.
template <class T>
std::vector<T> gather_to_root(const std::vector<T>& mine, const RankGroup& g) {
  if (g.size == 1) return mine;
  const long long n = static_cast<long long>(mine.size());
  std::vector<long long> sizes(std::size_t(g.size));
  MPI_Gather(&n, 1, MPI_LONG_LONG, sizes.data(), 1, MPI_LONG_LONG, 0, g.comm);
  std::vector<int> counts(std::size_t(g.size)), offsets(std::size_t(g.size));
  long long total = 0;
  for (int r = 0; r < g.size; ++r) {
    counts[std::size_t(r)] = int(sizes[std::size_t(r)]);
    offsets[std::size_t(r)] = int(total);
    total += sizes[std::size_t(r)];
  }
  if (total > 2147483647LL) throw std::runtime_error("gather: " + std::to_string(total) + " values exceed MPI's int counts");
  std::vector<T> all(g.rank == 0 ? std::size_t(total) : 0);
  MPI_Datatype element;
  MPI_Type_contiguous(int(sizeof(T)), MPI_BYTE, &element);
  MPI_Type_commit(&element);
  MPI_Gatherv(mine.data(), int(n), element, all.data(), counts.data(), offsets.data(), element, 0, g.comm);
  MPI_Type_free(&element);
  return all;
}

// This rank's rows of `all`, an array of b.total rows (row-major, the whole id order); `what`
// names the array in the error when its size does not fit.
template <class T>
std::vector<T> block_rows(const std::vector<T>& all, const IdBlock& b, const std::string& what) {
  if (b.total == 0 || all.size() % std::size_t(b.total) != 0)
    throw std::runtime_error(what + ": " + std::to_string(all.size()) + " values for " + std::to_string(b.total) +
                             " flowing particles (written with another scene?)");
  const std::size_t row = all.size() / std::size_t(b.total);
  return std::vector<T>(all.begin() + std::ptrdiff_t(row * std::size_t(b.first)),
                        all.begin() + std::ptrdiff_t(row * std::size_t(b.first + b.items)));
}

}  // namespace repose
