#pragma once
// One paired exchange of a row buffer with two ranks (send to one side, receive from the other). Device buffers go to MPI directly when MPI is CUDA-aware, and through host
// memory when it is not (host backends pass their buffers as they are).
#include <mpi.h>
#if __has_include(<mpi-ext.h>)
#include <mpi-ext.h>
#endif

#include <Kokkos_Core.hpp>
#include <type_traits>

#include "parallel/RowBuffer.hpp"

namespace repose {

// True when MPI may be handed device pointers (Open MPI's run-time query, where it exists).
inline bool mpi_is_device_aware() {
#if defined(MPIX_CUDA_AWARE_SUPPORT) && MPIX_CUDA_AWARE_SUPPORT
  return MPIX_Query_cuda_support() == 1;
#else
  return false;
#endif
}

// Known counts: nsend rows of `send` go to `to`, nrecv rows from `from` land in `recv`.
template <class Space>
void exchange_rows_into(MPI_Comm comm, const RowBuffer<Space>& send, int nsend, const RowBuffer<Space>& recv, int nrecv,
                        int to, int from, int tag) {
  const int width = int(send.extent(1));
  constexpr bool host = std::is_same<typename Space::memory_space, Kokkos::HostSpace>::value;
  if (host || mpi_is_device_aware()) {
    Kokkos::fence();
    MPI_Sendrecv(send.data(), nsend * width, MPI_DOUBLE, to, tag, recv.data(), nrecv * width, MPI_DOUBLE, from, tag,
                 comm, MPI_STATUS_IGNORE);
    return;
  }
  const auto hsend = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), send);
  auto hrecv = Kokkos::create_mirror_view(Kokkos::HostSpace(), recv);
  MPI_Sendrecv(hsend.data(), nsend * width, MPI_DOUBLE, to, tag, hrecv.data(), nrecv * width, MPI_DOUBLE, from, tag,
               comm, MPI_STATUS_IGNORE);
  Kokkos::deep_copy(recv, hrecv);
}

// Counts first, then the rows, into a new buffer.
template <class Space>
RowBuffer<Space> exchange_rows(MPI_Comm comm, const RowBuffer<Space>& send, int nsend, int to, int from, int tag) {
  int nrecv = 0;
  MPI_Sendrecv(&nsend, 1, MPI_INT, to, tag, &nrecv, 1, MPI_INT, from, tag, comm, MPI_STATUS_IGNORE);
  RowBuffer<Space> recv(Kokkos::view_alloc("recv", Kokkos::WithoutInitializing), nrecv, int(send.extent(1)));
  exchange_rows_into<Space>(comm, send, nsend, recv, nrecv, to, from, tag + 1);
  return recv;
}

}  // namespace repose
