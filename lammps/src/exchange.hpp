#pragma once
// The two collective patterns fix sem/cycle is built on, for trivially copyable records:
//  - send_to_ranks: each rank sends its own lists to chosen ranks (MPI_Alltoall of the counts,
//    then MPI_Alltoallv): the cost follows what is sent, plus P counts per rank;
//  - gather_to_all: every rank's list, concatenated in rank order, on every rank (Allgatherv).
#include <mpi.h>

#include <cstddef>
#include <cstring>
#include <type_traits>
#include <utility>
#include <vector>

namespace sempp::lammps {

template <class T>
struct Received {
  int from;  // sending rank
  T value;
};

// outbox[r]: the records for rank r. Returns the records sent to this rank, by sending rank.
template <class T>
std::vector<Received<T>> send_to_ranks(MPI_Comm comm, const std::vector<std::vector<T>>& outbox) {
  static_assert(std::is_trivially_copyable_v<T>);
  const int ranks = static_cast<int>(outbox.size());
  std::vector<int> send_bytes(ranks), recv_bytes(ranks), send_at(ranks), recv_at(ranks);
  std::vector<char> send;
  for (int r = 0; r < ranks; ++r) {
    send_at[r] = static_cast<int>(send.size());
    send_bytes[r] = static_cast<int>(outbox[r].size() * sizeof(T));
    const auto* p = reinterpret_cast<const char*>(outbox[r].data());
    send.insert(send.end(), p, p + send_bytes[r]);
  }
  MPI_Alltoall(send_bytes.data(), 1, MPI_INT, recv_bytes.data(), 1, MPI_INT, comm);
  int total = 0;
  for (int r = 0; r < ranks; ++r) recv_at[r] = total, total += recv_bytes[r];
  std::vector<char> recv(static_cast<std::size_t>(total));
  MPI_Alltoallv(send.data(), send_bytes.data(), send_at.data(), MPI_BYTE, recv.data(), recv_bytes.data(),
                recv_at.data(), MPI_BYTE, comm);
  std::vector<Received<T>> out;
  out.reserve(static_cast<std::size_t>(total) / sizeof(T));
  for (int r = 0; r < ranks; ++r)
    for (int b = recv_at[r]; b < recv_at[r] + recv_bytes[r]; b += static_cast<int>(sizeof(T))) {
      Received<T> x{r, T{}};
      std::memcpy(&x.value, recv.data() + b, sizeof(T));
      out.push_back(x);
    }
  return out;
}

template <class T>
std::vector<T> gather_to_all(MPI_Comm comm, const std::vector<T>& mine) {
  static_assert(std::is_trivially_copyable_v<T>);
  int ranks = 0;
  MPI_Comm_size(comm, &ranks);
  const int bytes = static_cast<int>(mine.size() * sizeof(T));
  std::vector<int> counts(ranks), at(ranks);
  MPI_Allgather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  int total = 0;
  for (int r = 0; r < ranks; ++r) at[r] = total, total += counts[r];
  std::vector<T> out(static_cast<std::size_t>(total) / sizeof(T));
  MPI_Allgatherv(mine.data(), bytes, MPI_BYTE, out.data(), counts.data(), at.data(), MPI_BYTE, comm);
  return out;
}

}  // namespace sempp::lammps
