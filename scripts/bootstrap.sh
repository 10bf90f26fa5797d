#!/usr/bin/env bash
# One-command set-up for a fresh Debian 12 machine:
#   scripts/bootstrap.sh run   install what is missing, build, run the realistic study
#                              (configs/uq-baseline.toml with its report, into BUILD_DIR/uq-baseline-run)
#   scripts/bootstrap.sh test  install what is missing, build, run the whole test suite
#   scripts/bootstrap.sh variants [asan] [tsan] [fuzz]  install clang for the CI variants, run
#                              scripts/ci-variants.sh (default: all three)
# Environment: BUILD_DIR (default build), JOBS (default nproc), CI=true turns warnings into errors.
set -euo pipefail

mode=${1:-}
case "$mode" in
  run|test|build|variants) ;;
  *) echo "usage: scripts/bootstrap.sh run|test|build|variants" >&2; exit 2 ;;
esac

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-$root/build}
jobs=${JOBS:-$(nproc)}

# Debian 12 packages the build and tests need (docs/running.md "Dependencies").
packages=(build-essential cmake pkg-config libeigen3-dev libtbb-dev libboost-dev catch2
          libbenchmark-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfmt-dev
          libopenmpi-dev openmpi-bin)
# The test suite also renders a report in headless Chromium (tests/test_report_screenshot.sh),
# with the DejaVu fonts the report's CSS names (installed with --no-install-recommends, so
# named explicitly rather than left to chromium's font recommendations).
if [ "$mode" = test ]; then packages+=(chromium fonts-dejavu-core); fi
# The CI variants only (sanitizers and libFuzzer, scripts/ci-variants.sh): clang and its
# runtimes.
if [ "$mode" = variants ]; then packages+=(clang-14 libclang-rt-14-dev); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "bootstrap: installing missing Debian packages: ${missing[*]}" >&2
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ "$mode" = variants ]; then exec bash "$root/scripts/ci-variants.sh" "${@:2}"; fi

werror=OFF
if [ "${CI:-}" = "true" ]; then werror=ON; fi
# MPI on (docs/running.md "Running on a cluster"): the mpirun tests run in test mode; a plain
# `cmake` without the option builds without MPI.
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DSERVOLIFE_WERROR=$werror \
  -DSERVOLIFE_MPI=ON >/dev/null
cmake --build "$build_dir" -j "$jobs"

case "$mode" in
  run)
    out=$build_dir/uq-baseline-run
    "$build_dir/servolife" run "$root/configs/uq-baseline.toml" --out "$out" --force \
      --samples-csv --report
    echo
    echo "bootstrap: the report is $out/report.html (one offline file; $out/report.md beside it)."
    echo "bootstrap: read first its Summary table (mean, B10 and the zero-life fraction p0: why B10"
    echo "bootstrap: is 0 here) and the rank-correlation chart (the clearance decides the life): see"
    echo "bootstrap: docs/user-guide.md \"Reading the results\"."
    ;;
  test) ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" ;;
  build) ;;
esac
