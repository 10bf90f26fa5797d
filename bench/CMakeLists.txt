# Google Benchmark programs, one per bench/bench_*.cpp. Reported in docs/performance.md, never asserted.
# serial_reference.cpp: the straightforward serial life model the engine is timed against
# (bench_serial_reference; checked by tests/test_serial_reference, which compiles it itself).
add_library(servolife_serial_reference STATIC serial_reference.cpp)
target_link_libraries(servolife_serial_reference PUBLIC servolife_engine PRIVATE servolife_warnings)

file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src IN LISTS BENCH_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE servolife_engine servolife_serial_reference
                        benchmark::benchmark servolife_warnings)
  target_compile_definitions(${name} PRIVATE SERVOLIFE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The machine's own 1 -> N thread scaling on shared-nothing work (no Google Benchmark: its
# multi-threaded rates are per thread, and this needs the wall-time ratio).
add_executable(host_scaling host_scaling.cpp)
target_link_libraries(host_scaling PRIVATE Threads::Threads servolife_warnings)
