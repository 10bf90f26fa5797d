# engine/util/: Helpers that know nothing of valves or Monte Carlo: errors, units, byte I/O, SHA-256,
# atomic output, signals, progress, JSON output guard, the MPI session.
target_sources(servolife_engine PRIVATE
  byte_io.hpp
  input_error.hpp
  json.cpp
  json.hpp
  output.cpp
  output.hpp
  progress.cpp
  progress.hpp
  sha256.cpp
  sha256.hpp
  signals.cpp
  signals.hpp
  units.hpp)
# The MPI sources only with SERVOLIFE_MPI (their headers are always there).
target_sources(servolife_engine PRIVATE mpi_rank.hpp mpi_session.hpp)
if(SERVOLIFE_MPI)
  target_sources(servolife_engine PRIVATE mpi_session.cpp)
endif()
