# Sampling, the TBB pipeline, statistics, config loading, reports and the CLI.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# The command-line layer (CLI11) is its own library: CLI11 2.1's headers construct a dozen
# validator objects in every file that includes them (~110 kB of code per object file), so
# only these files include it, in two unity batches (below).
set(CLI_SOURCES ${SOURCES})
list(FILTER CLI_SOURCES INCLUDE REGEX "/(cli|cli_values|cmd_[a-z_]+)\\.cpp$")
list(REMOVE_ITEM SOURCES ${CLI_SOURCES})
if(NOT SERVOLIFE_MPI)
  list(FILTER SOURCES EXCLUDE REGEX "/mpi_[^/]*\\.cpp$")  # MPI sources only with SERVOLIFE_MPI
endif()
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/engine/version.hpp @ONLY)
add_library(servolife_engine STATIC ${SOURCES})
target_include_directories(servolife_engine PUBLIC ${PROJECT_SOURCE_DIR}
                           ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(servolife_engine PUBLIC servolife_models TBB::tbb tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json fmt::fmt
                      PRIVATE servolife_warnings)

add_library(servolife_cli STATIC ${CLI_SOURCES})
target_link_libraries(servolife_cli PUBLIC servolife_engine CLI11::CLI11 PRIVATE servolife_warnings)
# One unity batch per core of the 2-core CI machine: CLI11's validator objects (above) are
# then compiled twice instead of once per command file. (A unity build of the rest of
# engine/ was measured slower: 282 s against 264 s for the whole Release build.)
set_target_properties(servolife_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE BATCH
                      UNITY_BUILD_BATCH_SIZE 9)

add_executable(servolife main.cpp)
target_link_libraries(servolife PRIVATE servolife_cli servolife_warnings)
set_target_properties(servolife PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(SERVOLIFE_MPI)
  target_link_libraries(servolife_engine PUBLIC MPI::MPI_C)
  # The C API from C++: without the deprecated C++ bindings of mpi.h.
  target_compile_definitions(servolife_engine PUBLIC SERVOLIFE_MPI=1 OMPI_SKIP_MPICXX=1
                             MPICH_SKIP_MPICXX=1)
endif()
