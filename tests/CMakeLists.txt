# One Catch2 executable per tests/test_*.cpp, so a broken test file never hides the others.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(servolife_catch_main STATIC catch_main.cpp)
target_link_libraries(servolife_catch_main PUBLIC Catch2::Catch2)
# Catch's runner is compiled at -O0 and, in the sanitizer builds, without instrumentation:
# it is third-party code, runs once per test program, and compiling it with ASan+UBSan at
# -O1 took 33 s, more than any other file (5 s like this; GCC 11.5 s at -O1, 8.9 s at -O0).
set(catch_main_options -O0)
if(SERVOLIFE_SANITIZE)
  list(APPEND catch_main_options -fno-sanitize=all)
endif()
set_source_files_properties(catch_main.cpp PROPERTIES COMPILE_OPTIONS "${catch_main_options}")

# Helpers compiled once for all test programs (tests/regex_support.hpp says why).
add_library(servolife_test_support STATIC process_support.cpp regex_support.cpp)
target_link_libraries(servolife_test_support PRIVATE servolife_warnings)

# test_config_mutants: ~2,600 runs of the binary (the Release suite runs them).
set(SERVOLIFE_LONG_TESTS test_resource_bounds test_key_effects test_report_memory test_config_mutants)

file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(NOT SERVOLIFE_MPI)  # mpirun tests only in an MPI build
  list(FILTER TEST_SOURCES EXCLUDE REGEX "/test_mpi[^/]*\\.cpp$")
endif()
foreach(src IN LISTS TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  # catch_discover_tests splits a test name at ';' into names that match nothing, and ctest
  # counts "no tests ran" as a pass: such a test would silently never run.
  file(STRINGS ${src} semicolon_names REGEX "TEST_CASE\\(\"[^\"]*;")
  if(semicolon_names)
    message(FATAL_ERROR "${src}: a TEST_CASE name contains ';' (ctest would never run it)")
  endif()
  # ctest passes the name to the test program, and Catch reads a name that starts with '-'
  # as an option ("--help ..." printed the help and passed; "--out ..." ran every test case
  # of the file into a report file named after the rest).
  file(STRINGS ${src} option_names REGEX "TEST_CASE\\(\"-")
  if(option_names)
    message(FATAL_ERROR "${src}: a TEST_CASE name starts with '-' (Catch takes it as an option)")
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE servolife_engine servolife_catch_main
                        servolife_test_support servolife_warnings)
  target_compile_definitions(${name} PRIVATE
    SERVOLIFE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SERVOLIFE_BINARY="$<TARGET_FILE:servolife>"
    $<$<BOOL:${SERVOLIFE_MPI}>:SERVOLIFE_MPIEXEC="${SERVOLIFE_MPIEXEC}">)
  add_dependencies(${name} servolife)
  if(name STREQUAL "test_serial_reference")  # the bench/ baseline it checks
    target_sources(${name} PRIVATE ${PROJECT_SOURCE_DIR}/bench/serial_reference.cpp)
  endif()
  # One precompiled header for all test programs (same flags): the first one builds it.
  if(SERVOLIFE_PCH)
    if(NOT DEFINED first_test)
      set(first_test ${name})
      target_precompile_headers(${name} PRIVATE ${SERVOLIFE_PCH_ENGINE} <catch2/catch.hpp>)
    else()
      target_precompile_headers(${name} REUSE_FROM ${first_test})
    endif()
  endif()
  # Label "long": tests too slow under the sanitizers (scripts/ci-variants.sh excludes them).
  if(name IN_LIST SERVOLIFE_LONG_TESTS)
    catch_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES LABELS long)
  else()
    catch_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
endforeach()

# Headless-Chromium rendering of a real report (SKIPPED, exit 77, when chromium is absent).
find_program(SERVOLIFE_CHROMIUM chromium)
if(NOT SERVOLIFE_CHROMIUM)
  message(STATUS "chromium not found: test report_screenshot will be reported as skipped")
endif()
add_test(NAME report_screenshot
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_report_screenshot.sh
                 $<TARGET_FILE:servolife> ${PROJECT_SOURCE_DIR})
set_tests_properties(report_screenshot PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240)

# The include direction (DEVELOPERS.md "Layout"): the tree passes, and a tree with wrong
# includes fails naming each file and line.
add_test(NAME layering_of_the_source_tree
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
add_test(NAME layering_check_names_each_wrong_include
         COMMAND ${CMAKE_COMMAND} -DCHECKER=${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake
                 -DTREE=${CMAKE_CURRENT_SOURCE_DIR}/layering/wrong
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_wrong_tree.cmake)
