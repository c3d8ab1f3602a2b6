#!/usr/bin/env bash
# The unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (no recovery: the first
# report fails the run), in the build folder build-asan. CI runs it after the test command
# (.ci/run); it is not part of scripts/run-tests.sh because its build takes 20-35 min on 2 cores.
# The fuzzing run is (scripts/run-fuzz.sh).
#
#   scripts/run-sanitizers.sh
#   SQE_SANITIZE_FILTER='Cli*' scripts/run-sanitizers.sh   # a gtest filter of your own
#
# The petsc backend is left out: Open MPI and PETSc keep allocations in their dlopen'ed plugins
# past MPI_Finalize, which LeakSanitizer reports from unknown modules (no suppression can name
# them); the petsc tests then skip, saying the backend is not available. The figure examples are
# not built here; the giraffe reference test and the documented CLI
# walk-through are left out (minutes under the sanitizers, and nothing they run is not run by
# the other tests), so the whole script stays near 15 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
jobs="$(nproc)"
filter="${SQE_SANITIZE_FILTER:--Giraffe*:*GiraffeReference*:CliDocs.*}"
if [ -z "${SQE_DATA_DIR:-}" ] && [ -d ../shared/data ]; then
  SQE_DATA_DIR="$(cd ../shared/data && pwd)"
fi
export SQE_DATA_DIR="${SQE_DATA_DIR:-}"

t0=$(date +%s)
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 $sanitize" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 $sanitize" \
  -DCMAKE_EXE_LINKER_FLAGS="$sanitize" -DCMAKE_SHARED_LINKER_FLAGS="$sanitize" \
  -DSQE_BUILD_EXAMPLES=OFF -DSQE_BUILD_BENCHMARKS=OFF -DSQE_WITH_PETSC=OFF >/dev/null
# sqe_tests: every part's test program; the CLI tests run the program, so it is built (and
# sanitized) too.
cmake --build build-asan -j "$jobs" --target sqe_tests sqe_cli
t1=$(date +%s)
echo "run-sanitizers: build $((t1 - t0)) s"

export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export LSAN_OPTIONS="suppressions=$root/scripts/sanitizers.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
echo "run-sanitizers: build-asan/tests/sqe_*_tests --gtest_filter=$filter (SQE_DATA_DIR=${SQE_DATA_DIR:-unset})"
# Every test program runs, and the run fails at the end if one of them failed.
failed=()
for program in ./build-asan/tests/sqe_*_tests; do
  echo "run-sanitizers: $(basename "$program")"
  "$program" --gtest_filter="$filter" --gtest_brief=1 || failed+=("$(basename "$program")")
done
t2=$(date +%s)
echo "run-sanitizers: sanitized unit tests $((t2 - t1)) s"

echo "run-sanitizers: total $((t2 - t0)) s"
if [ "${#failed[@]}" -gt 0 ]; then
  echo "run-sanitizers: failed: ${failed[*]}"
  exit 1
fi
