// Communicator: what the trainer needs from a group of processes -- rank, size, sums of
// gradients across processes (all-reduce), and gathering byte blobs (mined negatives).  The
// single-process one does nothing; MpiCommunicator (mpi_communicator.h, built only with MPI)
// runs it over MPI's C API.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace pcl_vote3deep {

class Communicator {
 public:
  using Ptr = std::shared_ptr<Communicator>;
  virtual ~Communicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// In place: data[i] = sum over processes of data[i].
  virtual void allReduceSum(float* data, std::size_t n) = 0;
  virtual void allReduceSum(double* data, std::size_t n) = 0;
  /// Every process's blob, in rank order, on every process.
  virtual std::vector<std::vector<std::uint8_t>> allGather(
      const std::vector<std::uint8_t>& blob) = 0;
  /// Root's blob on every process.
  virtual void broadcast(std::vector<std::uint8_t>& blob, int root) = 0;
  virtual void barrier() = 0;
};

/// One process: rank 0 of 1; reductions are identities.
class SingleProcessCommunicator : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void allReduceSum(float*, std::size_t) override {}
  void allReduceSum(double*, std::size_t) override {}
  std::vector<std::vector<std::uint8_t>> allGather(const std::vector<std::uint8_t>& blob) override {
    return {blob};
  }
  void broadcast(std::vector<std::uint8_t>&, int) override {}
  void barrier() override {}
};

}  // namespace pcl_vote3deep
