#include <mpi.h>

#include <vector>

#include "process_group.hpp"

namespace prps::cli {

ProcessGroup process_group(int& argc, char**& argv) {
  int started = 0;
  MPI_Initialized(&started);
  if (!started) MPI_Init(&argc, &argv);
  ProcessGroup g;
  MPI_Comm_rank(MPI_COMM_WORLD, &g.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g.size);
  const int rank = g.rank, size = g.size;
  // Rows as bytes: lengths first, then one Gatherv into rank 0 in rank order.
  g.gather = [rank, size](const std::string& mine) {
    int length = static_cast<int>(mine.size());
    std::vector<int> lengths(static_cast<std::size_t>(size));
    MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<int> offsets(static_cast<std::size_t>(size), 0);
    int total = 0;
    for (std::size_t r = 0; r < lengths.size(); ++r) {
      offsets[r] = total;
      total += lengths[r];
    }
    std::string all(rank == 0 ? static_cast<std::size_t>(total) : 0, '\0');
    MPI_Gatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR,
                0, MPI_COMM_WORLD);
    return all;
  };
  return g;
}

void end_process_group() {
  int started = 0, ended = 0;
  MPI_Initialized(&started);
  MPI_Finalized(&ended);
  if (started && !ended) MPI_Finalize();
}

}  // namespace prps::cli
