// One rank's refusal, known to every rank: the collective that turns "this
// rank could not go on" into the same error on all of them, so that no rank
// is left waiting in a later collective for a rank that has already thrown.
#pragma once

#include <mpi.h>

#include <climits>
#include <cstddef>
#include <string>

namespace polydem::parallel {

/// The text of the lowest-numbered rank of `comm` whose `mine` is not empty,
/// returned on every rank; "" when every rank's is empty. Collective: every
/// rank of `comm` calls it, with its own refusal's message or "" for none
/// (so a refusal must have a message: an empty one reads as none).
/// Which rank's message wins does not depend on timing, so the error a run
/// reports is the same from one run to the next.
inline std::string first_refusal(MPI_Comm comm, const std::string& mine) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  int first = mine.empty() ? INT_MAX : rank, lowest = INT_MAX;
  MPI_Allreduce(&first, &lowest, 1, MPI_INT, MPI_MIN, comm);
  if (lowest == INT_MAX) return "";
  int length = static_cast<int>(mine.size());
  MPI_Bcast(&length, 1, MPI_INT, lowest, comm);
  std::string text = rank == lowest ? mine : std::string(static_cast<std::size_t>(length), ' ');
  MPI_Bcast(text.data(), length, MPI_CHAR, lowest, comm);
  return text;
}

}  // namespace polydem::parallel
