# engine/cli/: the servolife program: main, the command registry and shared option helpers,
# and one file per command. The only code that includes CLI11: CLI11 2.1's headers construct a
# dozen validator objects in every file that includes them (~110 kB of code per object file).
add_library(servolife_cli STATIC
  cli.cpp
  cli.hpp
  cmd_bench.cpp
  cmd_config_keys.cpp
  cmd_curves.cpp
  cmd_elasticity.cpp
  cmd_life.cpp
  cmd_replay.cpp
  cmd_report.cpp
  cmd_require.cpp
  cmd_run.cpp
  cmd_sensitivity.cpp
  cmd_sobol.cpp
  cmd_step.cpp
  cmd_sweep.cpp
  cmd_threshold.cpp
  study_command.cpp
  study_command.hpp
  values.cpp
  values.hpp)
target_link_libraries(servolife_cli PUBLIC servolife_engine CLI11::CLI11 PRIVATE servolife_warnings)
# One unity batch per core of the 2-core CI machine: CLI11's validator objects (above) are
# then compiled twice instead of once per command file. (A unity build of the rest of
# engine/ was measured slower: 282 s against 264 s for the whole Release build.)
set_target_properties(servolife_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE BATCH
                      UNITY_BUILD_BATCH_SIZE 9)

add_executable(servolife main.cpp)
target_link_libraries(servolife PRIVATE servolife_cli servolife_warnings)
set_target_properties(servolife PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
