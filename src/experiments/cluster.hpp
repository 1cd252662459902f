#pragma once
// The MPI job this process belongs to: one rank of `mpirun -np K tres ...`, or a job of one
// when tres was started without mpirun (MPI is then never initialised).
#include <cstddef>

namespace tres::experiments {

class Cluster {
 public:
  // Joins the MPI job when the environment says mpirun started this process.
  Cluster();
  ~Cluster();
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool is_root() const { return rank_ == 0; }
  bool launched_by_mpirun() const { return initialised_; }
  void barrier() const;
  // Sum of `value` over all ranks (the value itself when alone).
  std::size_t sum(std::size_t value) const;

 private:
  int rank_ = 0, size_ = 1;
  bool initialised_ = false;
};

}  // namespace tres::experiments
