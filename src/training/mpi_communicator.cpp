#include "pcl_vote3deep/training/mpi_communicator.h"

#include <cstdlib>
#include <stdexcept>
#include <string>

#ifdef VOTE3DEEP_HAVE_MPI
#include <mpi.h>
#endif

namespace pcl_vote3deep {

bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

#ifdef VOTE3DEEP_HAVE_MPI

bool mpiAvailable() { return true; }

namespace {
void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS)
    throw std::runtime_error(std::string("MpiCommunicator: ") + what + " failed");
}
}  // namespace

MpiCommunicator::MpiCommunicator(int* argc, char*** argv) {
  int provided = 0;
  check(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiCommunicator::~MpiCommunicator() { MPI_Finalize(); }

void MpiCommunicator::allReduceSum(float* data, std::size_t n) {
  if (n == 0) return;
  check(MPI_Allreduce(MPI_IN_PLACE, data, static_cast<int>(n), MPI_FLOAT, MPI_SUM, MPI_COMM_WORLD),
        "MPI_Allreduce");
}

void MpiCommunicator::allReduceSum(double* data, std::size_t n) {
  if (n == 0) return;
  check(MPI_Allreduce(MPI_IN_PLACE, data, static_cast<int>(n), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD),
        "MPI_Allreduce");
}

std::vector<std::vector<std::uint8_t>> MpiCommunicator::allGather(
    const std::vector<std::uint8_t>& blob) {
  int mine = static_cast<int>(blob.size());
  std::vector<int> sizes(static_cast<std::size_t>(size_)), offsets(sizes.size());
  check(MPI_Allgather(&mine, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD),
        "MPI_Allgather");
  int total = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    offsets[i] = total;
    total += sizes[i];
  }
  std::vector<std::uint8_t> all(static_cast<std::size_t>(total));
  check(MPI_Allgatherv(blob.data(), mine, MPI_BYTE, all.data(), sizes.data(), offsets.data(),
                       MPI_BYTE, MPI_COMM_WORLD),
        "MPI_Allgatherv");
  std::vector<std::vector<std::uint8_t>> out(sizes.size());
  for (std::size_t i = 0; i < sizes.size(); ++i)
    out[i].assign(all.begin() + offsets[i], all.begin() + offsets[i] + sizes[i]);
  return out;
}

void MpiCommunicator::broadcast(std::vector<std::uint8_t>& blob, int root) {
  unsigned long long n = blob.size();
  check(MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, root, MPI_COMM_WORLD), "MPI_Bcast");
  blob.resize(n);
  check(MPI_Bcast(blob.data(), static_cast<int>(n), MPI_BYTE, root, MPI_COMM_WORLD), "MPI_Bcast");
}

void MpiCommunicator::barrier() { MPI_Barrier(MPI_COMM_WORLD); }

#else

bool mpiAvailable() { return false; }

MpiCommunicator::MpiCommunicator(int*, char***) {
  throw std::runtime_error(
      "MpiCommunicator: this build has no MPI support (configure with VOTE3DEEP_WITH_MPI=ON and "
      "OpenMPI installed)");
}
MpiCommunicator::~MpiCommunicator() = default;
void MpiCommunicator::allReduceSum(float*, std::size_t) {}
void MpiCommunicator::allReduceSum(double*, std::size_t) {}
std::vector<std::vector<std::uint8_t>> MpiCommunicator::allGather(
    const std::vector<std::uint8_t>& blob) {
  return {blob};
}
void MpiCommunicator::broadcast(std::vector<std::uint8_t>&, int) {}
void MpiCommunicator::barrier() {}

#endif

}  // namespace pcl_vote3deep
