# engine/mc/: The Monte-Carlo machinery: random streams, sampling plans, stopping, the oneTBB pipeline,
# sink, checkpoint, MPI run. Knows nothing of valves: a sample is an index and a plan point.
target_sources(servolife_engine PRIVATE
  batch_pipeline.hpp
  checkpoint.cpp
  checkpoint.hpp
  pipeline.cpp
  pipeline.hpp
  random_streams.cpp
  random_streams.hpp
  run_sink.cpp
  run_sink.hpp
  sample_error.cpp
  sample_error.hpp
  sampling_plan.cpp
  sampling_plan.hpp
  stopping.cpp
  stopping.hpp)
# The MPI sources only with SERVOLIFE_MPI (their headers are always there).
target_sources(servolife_engine PRIVATE mpi_run.hpp)
if(SERVOLIFE_MPI)
  target_sources(servolife_engine PRIVATE mpi_run.cpp)
endif()
