#include "experiments/cluster.hpp"

#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#include <mpi.h>

namespace tres::experiments {
namespace {

// OpenMPI's launcher (and PMIx-based ones) set these in every rank's environment.
bool started_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr;
}

}  // namespace

Cluster::Cluster() {
  if (!started_by_mpirun()) return;
  int provided = 0;
  // Only the main thread talks to MPI; oneTBB's workers never do.
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    throw std::runtime_error("MPI: cannot join the job started by mpirun");
  initialised_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Cluster::~Cluster() {
  if (initialised_) MPI_Finalize();
}

void Cluster::barrier() const {
  if (initialised_) MPI_Barrier(MPI_COMM_WORLD);
}

std::size_t Cluster::sum(std::size_t value) const {
  if (!initialised_) return value;
  std::uint64_t mine = value, total = 0;
  MPI_Allreduce(&mine, &total, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  return static_cast<std::size_t>(total);
}

}  // namespace tres::experiments
