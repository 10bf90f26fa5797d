cmake_minimum_required(VERSION 3.25)
project(servolife VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Monte-Carlo reliability engine for deflector-jet pressure servo valves")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Static libraries' objects compile without waiting for the libraries they link (the
# dependency matters only at link time): with make's per-target ordering the
# distributions <- models <- engine chain otherwise leaves a core idle during each PCH.
set(CMAKE_OPTIMIZE_DEPENDENCIES ON)

option(SERVOLIFE_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(SERVOLIFE_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SERVOLIFE_BUILD_BENCH "Build the Google Benchmark programs" ON)

# CI variants (scripts/ci-variants.sh). SERVOLIFE_SANITIZE is a -fsanitize= list, e.g.
# "address,undefined" or "thread", applied to every target (sanitizers abort on the first
# report: -fno-sanitize-recover). SERVOLIFE_FUZZ (clang only) adds the libFuzzer target
# fuzz_config (tests/fuzz/).
set(SERVOLIFE_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")
option(SERVOLIFE_FUZZ "Build the libFuzzer targets in tests/fuzz (clang)" OFF)
if(SERVOLIFE_SANITIZE)
  # Line tables are all a sanitizer report needs for file:line stack frames; full -g would
  # also override the variants' -gline-tables-only and cost ~a third of their build time.
  add_compile_options(-fsanitize=${SERVOLIFE_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer
                      $<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>)
  add_link_options(-fsanitize=${SERVOLIFE_SANITIZE})
endif()
if(SERVOLIFE_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SERVOLIFE_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)

# Common warning set, applied to every project target through this interface library.
add_library(servolife_warnings INTERFACE)
target_compile_options(servolife_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor)
if(SERVOLIFE_WERROR)
  target_compile_options(servolife_warnings INTERFACE -Werror)
endif()

# ---- MPI (optional; docs/running.md "Running on a cluster") ---------------------------------------
# -DSERVOLIFE_MPI=ON builds `mpirun -np K servolife run ...` (engine/mpi_*.cpp, Debian
# libopenmpi-dev + openmpi-bin) and its tests. Off by default: nothing MPI-related is built.
option(SERVOLIFE_MPI "Distribute runs over MPI ranks (Open MPI)" OFF)
if(SERVOLIFE_MPI)
  enable_language(C)  # FindMPI probes the C bindings with the C compiler
  find_package(MPI REQUIRED COMPONENTS C)
  find_program(SERVOLIFE_MPIEXEC NAMES mpirun mpiexec REQUIRED)
endif()
# ---- end MPI ------------------------------------------------------------------------------

# Dependency direction: distributions <- models <- engine, never back; within engine/, the
# folders' direction of DEVELOPERS.md "Layout".
add_subdirectory(distributions)
add_subdirectory(models)
add_subdirectory(engine)

# The include direction is checked before the engine compiles, again whenever a source file
# changes: a wrong include fails the build naming the file and line (cmake/check_layering.cmake).
file(GLOB_RECURSE SERVOLIFE_LAYERED_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/*.[ch]pp
     ${PROJECT_SOURCE_DIR}/models/*.[ch]pp ${PROJECT_SOURCE_DIR}/distributions/*.[ch]pp)
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/layering.stamp
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DSTAMP=${PROJECT_BINARY_DIR}/layering.stamp
          -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake
  DEPENDS ${SERVOLIFE_LAYERED_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake
  COMMENT "Checking the include direction of engine/, models/, distributions/")
add_custom_target(servolife_layering DEPENDS ${PROJECT_BINARY_DIR}/layering.stamp)
add_dependencies(servolife_distributions servolife_layering)

# Precompiled headers: the heavy third-party headers (Boost.Math/Odeint, Eigen, toml++,
# nlohmann-json, fmt, Catch2) once per target instead of once per file. Cuts the build
# time of every configuration (CI builds three); no effect on the code. servolife_cli has
# none: its two unity batches compile as fast without one (GCC 19.6 s either way), and GCC
# took 27.5 s to build a CLI PCH.
option(SERVOLIFE_PCH "Precompile the heavy third-party headers" ON)
set(SERVOLIFE_PCH_DISTRIBUTIONS <algorithm> <array> <cmath> <limits> <map> <optional> <string>
    <vector> <variant> <boost/math/distributions/normal.hpp>
    <boost/math/special_functions/gamma.hpp> <boost/math/tools/roots.hpp>)
set(SERVOLIFE_PCH_MODELS ${SERVOLIFE_PCH_DISTRIBUTIONS} <boost/math/quadrature/gauss_kronrod.hpp>
    <boost/numeric/odeint.hpp> <Eigen/Dense>)
set(SERVOLIFE_PCH_ENGINE ${SERVOLIFE_PCH_MODELS} <fmt/format.h> <nlohmann/json.hpp>
    <toml++/toml.h> <tbb/parallel_pipeline.h>)
if(SERVOLIFE_PCH)
  target_precompile_headers(servolife_distributions PRIVATE ${SERVOLIFE_PCH_DISTRIBUTIONS})
  target_precompile_headers(servolife_models PRIVATE ${SERVOLIFE_PCH_MODELS})
  target_precompile_headers(servolife_engine PRIVATE ${SERVOLIFE_PCH_ENGINE})
endif()

if(SERVOLIFE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SERVOLIFE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SERVOLIFE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
