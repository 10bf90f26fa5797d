#pragma once
// MPI for the whole program (built with -DSERVOLIFE_MPI=ON only). main() holds one session:
// when the process was started by mpirun/srun (their environment variables say so) it
// initializes MPI (MPI_THREAD_FUNNELED: only the main thread calls MPI), points stdout of
// ranks other than 0 at /dev/null (rank 0 prints the results) and finalizes at the end.
// Started alone, the program runs without MPI, as the default build.
namespace servolife {

class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

// Abort the whole job (MPI_Abort) after printing "servolife: rank R: <message>" on stderr.
[[noreturn]] void mpi_abort(const char* message, int code);

}  // namespace servolife
