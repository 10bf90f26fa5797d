# The layering check fails on a tree with wrong includes and names each file and line:
# cmake -DCHECKER=cmake/check_layering.cmake -DTREE=tests/layering/wrong -P this file.
execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${TREE} -P ${CHECKER}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX REPLACE "[ \t\r\n]+" " " text "${out}${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "the check passed a tree with five wrong includes:\n${text}")
endif()
foreach(expected
    "layering: 5 wrong include"
    "engine/loose.cpp:1: engine/ holds only folders"
    "engine/mc/sink_with_valves.cpp:3: mc/ may not include engine/run/life_evaluator.hpp (mc/ may include: mc stats util)"
    "engine/stats/mode_counts.hpp:4: stats/ may not include models/life.hpp (stats/ may include: stats util)"
    "engine/util/parses_options.hpp:4: <CLI/CLI.hpp> is included only in engine/ folders: cli"
    "models/wear.hpp:3: models/ may not include engine/config/config.hpp (models/ may include: models distributions)")
  string(FIND "${text}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "missing from the check's output: '${expected}'\noutput: ${text}")
  endif()
endforeach()
