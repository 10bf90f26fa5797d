#!/usr/bin/env bash
# CI variants beyond the Release suite (docs/testing.md), each in its own build directory
# and building only the targets it needs; .ci/run runs all three after the Release suite:
#   asan   clang build (-O1, line tables) with -fsanitize=address,undefined
#          -fno-sanitize-recover: the whole test suite except the tests labelled "long"
#          (tests/CMakeLists.txt)
#   tsan   ThreadSanitizer on the tests that run oneTBB threads (pipeline, Monte Carlo, CLI)
#   fuzz   libFuzzer on config loading, the report's inputs (summary.json, samples.csv, the
#          study documents) and checkpoint reading (tests/fuzz/fuzz_*.cpp), each from its seed
#          corpus, FUZZ_SECONDS (default 120) seconds in all (fuzz_targets below), ASan+UBSan
#          (built in build-asan with the asan variant's libraries); with all three it runs
#          beside tsan (run_tsan_beside_fuzz below)
# Usage: scripts/ci-variants.sh [asan] [tsan] [fuzz]   (default: all three)
# Environment: JOBS (default nproc), FUZZ_SECONDS.
# Needs clang-14 and libclang-rt-14-dev (scripts/bootstrap.sh variants installs them).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=${JOBS:-$(nproc)}
fuzz_seconds=${FUZZ_SECONDS:-120}
variants=("$@")
if ((${#variants[@]} == 0)); then variants=(asan tsan fuzz); fi
# Warnings are errors in the GCC Release build (scripts/bootstrap.sh test); clang warns about
# other things (e.g. -Wunused-const-variable), so the sanitizer builds do not add -Werror.
werror=OFF

# Sanitizer builds use clang: its runtimes (libclang-rt-14-dev) serve all three variants.
export CC=clang-14 CXX=clang++-14
common=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only"
        -DSERVOLIFE_BUILD_BENCH=OFF -DSERVOLIFE_WERROR=$werror)

timed() {  # timed LABEL COMMAND...: run and report the wall time
  local label=$1 start=$SECONDS
  shift
  "$@"
  echo "ci-variants: $label took $((SECONDS - start)) s" >&2
}

# The ASan+UBSan build also builds the fuzz target (SERVOLIFE_FUZZ: the libraries get
# libFuzzer's coverage instrumentation, whose hooks the ASan runtime provides to the tests),
# so the asan and fuzz variants share one build of the libraries (build-asan).
build_asan() {  # build_asan [cmake --build args...]
  cmake -S "$root" -B "$root/build-asan" "${common[@]}" -DSERVOLIFE_SANITIZE=address,undefined \
    -DSERVOLIFE_FUZZ=ON >/dev/null
  cmake --build "$root/build-asan" -j "$jobs" "$@"
}

run_asan() {
  local dir=$root/build-asan
  timed "asan configure+build" build_asan
  # detect_leaks: the suite must not leak; halt_on_error is the default for ASan and forced
  # for UBSan by -fno-sanitize-recover.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    timed "asan ctest" ctest --test-dir "$dir" --output-on-failure -j "$jobs" -LE long
}

# Tests that run the oneTBB pipeline in-process (the CLI tests run the binary, so it is
# built with TSan too).
tsan_tests=(test_pipeline test_monte_carlo test_cli_engine)

run_tsan() {
  local dir=$root/build-tsan
  timed "tsan configure+build" bash -c "cmake -S '$root' -B '$dir' ${common[*]@Q} \
    -DSERVOLIFE_SANITIZE=thread >/dev/null && cmake --build '$dir' -j $jobs \
    --target servolife ${tsan_tests[*]}"
  # TBB's own synchronisation is not all visible to TSan: tests/tsan.supp silences reports
  # whose frames are all inside libtbb (see the file), nothing of servolife's.
  # test_cli_engine (the longest) runs beside the other two, which run one after the other:
  # the programs use at most 2 threads each, so together they fill the 2 cores.
  local start=$SECONDS status=0
  run_tsan_program "$dir" test_cli_engine > "$dir/test_cli_engine.log" 2>&1 &
  local background=$!
  run_tsan_program "$dir" test_pipeline && run_tsan_program "$dir" test_monte_carlo || status=1
  if wait "$background"; then tail -n 2 "$dir/test_cli_engine.log"; else
    cat "$dir/test_cli_engine.log" >&2
    status=1
  fi
  echo "ci-variants: tsan ${tsan_tests[*]} took $((SECONDS - start)) s" >&2
  return "$status"
}

run_tsan_program() {  # run_tsan_program BUILD_DIR TEST
  (cd "$root" && TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$root/tests/tsan.supp" \
    "$1/tests/$2")
}

# The fuzz targets (tests/fuzz/) and their shares of FUZZ_SECONDS (twelfths): config loading
# the most, then the report's summary.json, samples.csv and study documents, then the
# checkpoint reader (the smallest input language).
fuzz_targets=(config:4 report:3 samples_csv:2 study:2 checkpoint:1)

run_fuzz() {
  local dir=$root/build-asan
  local names=() entry
  for entry in "${fuzz_targets[@]}"; do names+=("fuzz_${entry%%:*}"); done
  timed "fuzz configure+build" build_asan --target "${names[@]}"
  # New inputs go to a scratch directory; the committed corpora are read only.
  local scratch status=0
  scratch=$(mktemp -d)
  trap 'rm -rf "$scratch"' RETURN
  for entry in "${fuzz_targets[@]}"; do
    local name=${entry%%:*} share=${entry##*:}
    local seconds=$((fuzz_seconds * share / 12)) corpus=$root/tests/fuzz/corpus_$name
    ((seconds >= 5)) || seconds=5
    [[ $name == config ]] && corpus=$root/tests/fuzz/corpus
    mkdir -p "$scratch/$name"
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      timed "fuzz_$name ${seconds} s" "$dir/tests/fuzz/fuzz_$name" -max_total_time="$seconds" \
      -timeout=10 -rss_limit_mb=1024 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$scratch/$name-" "$scratch/$name" "$corpus" || status=1
  done
  if ((status != 0)); then
    echo "ci-variants: a fuzz target failed; its input is in $scratch (kept)" >&2
    trap - RETURN
  fi
  return "$status"
}

# tsan and fuzz together (the default, and CI): libFuzzer is one process, so its FUZZ_SECONDS
# of wall time run beside the tsan build and programs instead of after them: the variants
# finish ~40 s sooner on 2 cores, and the fuzzer gets a fair share of them (about two thirds
# of a core, so fewer inputs than alone: docs/testing.md). Its log is printed when it ends.
run_tsan_beside_fuzz() {
  local log=$root/build-asan/fuzz.log
  mkdir -p "$root/build-asan"
  bash "${BASH_SOURCE[0]}" fuzz > "$log" 2>&1 &
  local fuzz=$!
  local status=0
  run_tsan || status=1
  if wait "$fuzz"; then grep -E "ci-variants:|stat::number_of_executed_units|Done [0-9]+ runs" "$log" || true; else
    cat "$log" >&2
    echo "ci-variants: fuzz failed (log above)" >&2
    status=1
  fi
  return "$status"
}

want() { [[ " ${variants[*]} " == *" $1 "* ]]; }
for v in "${variants[@]}"; do
  case "$v" in
    asan|tsan|fuzz) ;;
    *) echo "usage: scripts/ci-variants.sh [asan] [tsan] [fuzz]" >&2; exit 2 ;;
  esac
done
# Always in this order, whatever the order of the arguments.
if want asan; then run_asan; fi
if want tsan && want fuzz; then
  run_tsan_beside_fuzz
elif want tsan; then
  run_tsan
elif want fuzz; then
  run_fuzz
fi
