// rheodem/parallel/mpi_exchange.hpp — the few MPI operations the domain decomposition needs:
// reductions, exchanges of byte buffers (one per destination rank: all to all, or sparse, with
// messages only between the ranks that have something to send) and the neighbour-only exchange
// of the per-step ghost refresh.
//
// Only this header and parallel/grid_domain.hpp (with slab_domain.hpp) include <mpi.h>; a build without
// RHEODEM_MPI never sees them.
#pragma once

// Only MPI's C interface is used: skip the deprecated C++ bindings, which warn under -Wextra.
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "rheodem/core/error.hpp"

namespace rheodem::parallel {

/// Append the bytes of a trivially copyable value to a buffer.
template <class T>
void put(std::vector<char>& buf, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  const std::size_t at = buf.size();
  buf.resize(at + sizeof(T));
  std::memcpy(buf.data() + at, &v, sizeof(T));
}
/// Read a value written by put() at `at`, and advance `at` past it.
template <class T>
T take(const char* buf, std::size_t& at) {
  static_assert(std::is_trivially_copyable_v<T>);
  T v;
  std::memcpy(&v, buf + at, sizeof(T));
  at += sizeof(T);
  return v;
}

namespace detail {
inline void mpi_check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw configuration_error(std::string("MPI call failed: ") + what);
}
}  // namespace detail

/// Buffers out[r] go to rank r; the result holds what every rank sent here, concatenated in
/// rank order (so the order of what arrives does not depend on timing), with `from` (optional)
/// receiving the byte offsets of each source's part (size ranks + 1).
inline std::vector<char> all_to_all(MPI_Comm comm, const std::vector<std::vector<char>>& out,
                                    std::vector<int>* from = nullptr) {
  const int P = static_cast<int>(out.size());
  std::vector<int> send_n(P), recv_n(P), send_at(P + 1, 0), recv_at(P + 1, 0);
  for (int r = 0; r < P; ++r) send_n[r] = static_cast<int>(out[r].size());
  detail::mpi_check(MPI_Alltoall(send_n.data(), 1, MPI_INT, recv_n.data(), 1, MPI_INT, comm), "MPI_Alltoall");
  for (int r = 0; r < P; ++r) {
    send_at[r + 1] = send_at[r] + send_n[r];
    recv_at[r + 1] = recv_at[r] + recv_n[r];
  }
  std::vector<char> send(static_cast<std::size_t>(send_at[P])), recv(static_cast<std::size_t>(recv_at[P]));
  for (int r = 0; r < P; ++r)
    if (send_n[r] > 0) std::memcpy(send.data() + send_at[r], out[r].data(), out[r].size());
  detail::mpi_check(MPI_Alltoallv(send.data(), send_n.data(), send_at.data(), MPI_BYTE, recv.data(), recv_n.data(),
                                  recv_at.data(), MPI_BYTE, comm),
                    "MPI_Alltoallv");
  if (from) *from = recv_at;
  return recv;
}

/// The same result as all_to_all, with messages only between the ranks that have something to
/// send each other: no rank learns every other rank's byte count, so a rebuild's migration and
/// ghost exchange cost O(partners), not O(P), messages per rank, whoever the partners are (a
/// particle streaming across many sub-domains included). The receivers do not know their
/// sources: each rank sends with synchronous sends (complete once matched), receives whatever
/// arrives, and enters a non-blocking barrier once its own sends are complete; when the barrier
/// completes every message has been received (the NBX scheme of Hoefler, Siebert & Lumsdaine,
/// PPoPP 2010). `tag` must differ between consecutive exchanges on `comm` (the caller alternates
/// two): a rank can start the next exchange while another is still receiving this one.
inline std::vector<char> sparse_exchange(MPI_Comm comm, const std::vector<std::vector<char>>& out, int tag,
                                         std::vector<int>* from = nullptr) {
  const int P = static_cast<int>(out.size());
  std::vector<MPI_Request> sends;
  for (int r = 0; r < P; ++r)
    if (!out[r].empty()) {
      sends.emplace_back();
      detail::mpi_check(MPI_Issend(out[r].data(), static_cast<int>(out[r].size()), MPI_BYTE, r, tag, comm, &sends.back()),
                        "MPI_Issend");
    }
  std::vector<std::vector<char>> got(P);
  MPI_Request barrier = MPI_REQUEST_NULL;
  bool in_barrier = false;
  for (;;) {
    int arrived = 0;
    MPI_Status st;
    detail::mpi_check(MPI_Iprobe(MPI_ANY_SOURCE, tag, comm, &arrived, &st), "MPI_Iprobe");
    if (arrived) {
      int bytes = 0;
      detail::mpi_check(MPI_Get_count(&st, MPI_BYTE, &bytes), "MPI_Get_count");
      auto& buf = got[st.MPI_SOURCE];
      buf.resize(static_cast<std::size_t>(bytes));
      detail::mpi_check(MPI_Recv(buf.data(), bytes, MPI_BYTE, st.MPI_SOURCE, tag, comm, MPI_STATUS_IGNORE), "MPI_Recv");
      continue;
    }
    int done = 0;
    if (!in_barrier) {
      detail::mpi_check(MPI_Testall(static_cast<int>(sends.size()), sends.data(), &done, MPI_STATUSES_IGNORE),
                        "MPI_Testall");
      if (done) {
        detail::mpi_check(MPI_Ibarrier(comm, &barrier), "MPI_Ibarrier");
        in_barrier = true;
      }
    } else {
      detail::mpi_check(MPI_Test(&barrier, &done, MPI_STATUS_IGNORE), "MPI_Test");
      if (done) break;
    }
  }
  // in rank order, whatever the order of arrival
  std::vector<int> at(P + 1, 0);
  for (int r = 0; r < P; ++r) at[r + 1] = at[r] + static_cast<int>(got[r].size());
  std::vector<char> in(static_cast<std::size_t>(at[P]));
  for (int r = 0; r < P; ++r)
    if (!got[r].empty()) std::memcpy(in.data() + at[r], got[r].data(), got[r].size());
  if (from) *from = at;
  return in;
}

/// The exchange of a ghost refresh, where every rank knows what each source sends (`known`, in
/// bytes): point-to-point messages to and from only the ranks with something to exchange (the
/// neighbours of a slab, not all P ranks), straight from and into the caller's buffers (`in`
/// keeps its capacity from step to step: no allocation per step). `in` gets what arrives,
/// concatenated in rank order, as all_to_all gives it.
inline void neighbour_exchange(MPI_Comm comm, const std::vector<std::vector<char>>& out, const std::vector<int>& known,
                               std::vector<char>& in, std::vector<MPI_Request>& requests) {
  const int P = static_cast<int>(out.size());
  std::size_t total = 0;
  for (int r = 0; r < P; ++r) total += static_cast<std::size_t>(known[r]);
  in.resize(total);
  requests.clear();
  constexpr int tag = 0x524f;  // any fixed tag (below 32767, every MPI's bound): one message per pair and exchange, completed before the next
  std::size_t at = 0;
  for (int r = 0; r < P; ++r) {
    if (known[r] > 0) {
      requests.emplace_back();
      detail::mpi_check(MPI_Irecv(in.data() + at, known[r], MPI_BYTE, r, tag, comm, &requests.back()), "MPI_Irecv");
    }
    at += static_cast<std::size_t>(known[r]);
  }
  for (int r = 0; r < P; ++r)
    if (!out[r].empty()) {
      requests.emplace_back();
      detail::mpi_check(MPI_Isend(out[r].data(), static_cast<int>(out[r].size()), MPI_BYTE, r, tag, comm, &requests.back()),
                        "MPI_Isend");
    }
  if (!requests.empty())
    detail::mpi_check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
}

}  // namespace rheodem::parallel
