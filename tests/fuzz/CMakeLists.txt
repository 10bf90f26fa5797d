# libFuzzer targets (configure with -DSERVOLIFE_FUZZ=ON and clang; scripts/ci-variants.sh).
# The engine libraries get coverage instrumentation too (fuzzer-no-link), so the fuzzer sees
# the readers' branches. Each target has its seed corpus in tests/fuzz/corpus_<name>/
# (fuzz_config: tests/fuzz/corpus/).
foreach(lib servolife_distributions servolife_models servolife_engine)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()
foreach(target fuzz_config fuzz_report fuzz_samples_csv fuzz_study fuzz_checkpoint)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE servolife_engine servolife_warnings)
endforeach()
