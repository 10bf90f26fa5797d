#include <exception>
#include <iostream>
#include <string>

#include "engine/cli/cli.hpp"
#if SERVOLIFE_MPI
#include "engine/util/mpi_rank.hpp"
#include "engine/util/mpi_session.hpp"
#endif

int main(int argc, char** argv) {
#if SERVOLIFE_MPI
  const servolife::MpiSession mpi(&argc, &argv);  // MPI only when started by mpirun/srun
#endif
  try {
    return servolife::run_cli(argc, argv);
  } catch (const std::exception& e) {
    // Anything reaching here is an internal error, not bad input.
#if SERVOLIFE_MPI
    // One rank alone failing must end the job, not leave the others waiting for it.
    if (servolife::mpi_ranks() > 1) {
      servolife::mpi_abort((std::string("internal error: ") + e.what()).c_str(), 1);
    }
#endif
    std::cerr << "servolife: internal error: " << e.what() << '\n';
    return 1;
  }
}
