# The engine: one static library whose sources each folder lists (its CMakeLists.txt), and the
# CLI (cli/) on top. The folders are the architecture; the include direction between them is
# DEVELOPERS.md "Layout" and is checked at configure time (cmake/check_layering.cmake).
configure_file(util/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/engine/util/version.hpp
               @ONLY)
add_library(servolife_engine STATIC)
target_include_directories(servolife_engine PUBLIC ${PROJECT_SOURCE_DIR}
                           ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(servolife_engine PUBLIC servolife_models TBB::tbb tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json fmt::fmt
                      PRIVATE servolife_warnings)
if(SERVOLIFE_MPI)
  target_link_libraries(servolife_engine PUBLIC MPI::MPI_C)
  # The C API from C++: without the deprecated C++ bindings of mpi.h.
  target_compile_definitions(servolife_engine PUBLIC SERVOLIFE_MPI=1 OMPI_SKIP_MPICXX=1
                             MPICH_SKIP_MPICXX=1)
endif()
foreach(folder util toml stats config mc run deterministic studies report)
  add_subdirectory(${folder})
endforeach()

# cli/: the command-line layer, its own library and the only code that includes CLI11.
add_subdirectory(cli)
