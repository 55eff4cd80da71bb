// MpiCommunicator: Communicator over MPI_COMM_WORLD through MPI's C API.  Only built when the
// project is configured with MPI (VOTE3DEEP_WITH_MPI and OpenMPI found); the header itself has
// no MPI types, so apps need no MPI headers.
#pragma once

#include <memory>

#include "pcl_vote3deep/training/communicator.h"

namespace pcl_vote3deep {

/// True if this library was built with MPI support.
bool mpiAvailable();
/// True if the process looks started by mpirun/mpiexec (OpenMPI, MPICH or PMI environment).
bool launchedByMpi();

/// Initialises MPI (MPI_Init) on construction and finalises it on destruction; one per process.
/// Throws std::runtime_error if MPI is not available in this build.
class MpiCommunicator : public Communicator {
 public:
  MpiCommunicator(int* argc, char*** argv);
  ~MpiCommunicator() override;
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void allReduceSum(float* data, std::size_t n) override;
  void allReduceSum(double* data, std::size_t n) override;
  std::vector<std::vector<std::uint8_t>> allGather(const std::vector<std::uint8_t>& blob) override;
  void broadcast(std::vector<std::uint8_t>& blob, int root) override;
  void barrier() override;

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace pcl_vote3deep
