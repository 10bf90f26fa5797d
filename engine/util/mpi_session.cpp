#include "engine/util/mpi_session.hpp"

#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <initializer_list>

#include "engine/util/mpi_rank.hpp"

namespace servolife {

namespace {

bool launched_by_mpi() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(var) != nullptr) return true;
  }
  return false;
}

bool mpi_active() {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  return initialized != 0 && finalized == 0;
}

}  // namespace

int mpi_rank() {
  if (!mpi_active()) return 0;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

int mpi_ranks() {
  if (!mpi_active()) return 1;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

MpiSession::MpiSession(int* argc, char*** argv) {
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) mpi_abort("MPI lacks MPI_THREAD_FUNNELED support", 1);
  if (mpi_rank() != 0 && std::freopen("/dev/null", "w", stdout) == nullptr) {
    mpi_abort("cannot silence stdout", 1);
  }
}

MpiSession::~MpiSession() {
  if (mpi_active()) MPI_Finalize();
}

void mpi_abort(const char* message, int code) {
  std::fprintf(stderr, "servolife: rank %d: %s\n", mpi_rank(), message);
  std::fflush(stderr);
  if (mpi_active()) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

}  // namespace servolife
