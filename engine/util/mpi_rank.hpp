#pragma once
// Which MPI rank this process is. Built without SERVOLIFE_MPI (the default) there is one
// process and these are constants; with it, see engine/util/mpi_session.hpp.
namespace servolife {

#if SERVOLIFE_MPI
int mpi_rank();   // 0 without mpirun
int mpi_ranks();  // 1 without mpirun
#else
constexpr int mpi_rank() {
  return 0;
}
constexpr int mpi_ranks() {
  return 1;
}
#endif

// Rank 0 alone writes files and prints results; the other ranks run the same command in
// lockstep and lend their cores to the distributed sampling (run_samples_distributed).
inline bool is_output_rank() {
  return mpi_rank() == 0;
}

}  // namespace servolife
