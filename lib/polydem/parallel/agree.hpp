// One rank's refusal, known to every rank: the collective that turns "this
// rank could not go on" into the same error on all of them, so that no rank
// is left waiting in a later collective for a rank that has already thrown.
#pragma once

#include <mpi.h>

#include <climits>
#include <cstddef>
#include <string>

namespace polydem::parallel {

/// Whether any rank of `comm` refused, and if so the message of the
/// lowest-numbered one that did, returned on every rank ("" when none did).
/// Collective: every rank of `comm` calls it, saying whether it refused and
/// why. A refusal always comes back as a refusal: one with an empty message
/// is given the text "refused on rank K". Which rank's message wins does not
/// depend on timing, so the error a run reports is the same from one run to
/// the next.
inline std::string first_refusal(MPI_Comm comm, bool refused, const std::string& message) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const std::string mine = !refused ? "" : message.empty() ? "refused on rank " + std::to_string(rank) : message;
  int first = refused ? rank : INT_MAX, lowest = INT_MAX;
  MPI_Allreduce(&first, &lowest, 1, MPI_INT, MPI_MIN, comm);
  if (lowest == INT_MAX) return "";
  int length = static_cast<int>(mine.size());
  MPI_Bcast(&length, 1, MPI_INT, lowest, comm);
  std::string text = rank == lowest ? mine : std::string(static_cast<std::size_t>(length), ' ');
  MPI_Bcast(text.data(), length, MPI_CHAR, lowest, comm);
  return text;
}

/// The same where a non-empty `mine` is the refusal and "" none (the
/// halo's agree()).
inline std::string first_refusal(MPI_Comm comm, const std::string& mine) {
  return first_refusal(comm, !mine.empty(), mine);
}

}  // namespace polydem::parallel
