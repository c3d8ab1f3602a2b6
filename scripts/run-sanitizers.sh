#!/usr/bin/env bash
# The unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (no recovery: the first
# report fails the run), then a short libFuzzer run of the mesh readers and a replay of its
# corpus when clang is present (skipped, saying so, otherwise). Separate build folders:
# build-asan (gcc or the default compiler) and build-fuzz (clang). Not called by run-tests.sh:
# its build alone took 35 min on a loaded 2-core machine, so CI runs it as a separate job.
#
#   scripts/run-sanitizers.sh                 # sanitized unit tests + 60 s of fuzzing
#   SQE_FUZZ_SECONDS=300 scripts/run-sanitizers.sh
#   SQE_SANITIZE_FILTER='Cli*' scripts/run-sanitizers.sh   # a gtest filter of your own
#
# The figure examples are not built here; the giraffe reference test and the documented CLI
# walk-through are left out (minutes under the sanitizers, and nothing they run is not run by
# the other tests), so the whole script stays near 15 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
jobs="$(nproc)"
fuzz_seconds="${SQE_FUZZ_SECONDS:-60}"
filter="${SQE_SANITIZE_FILTER:--Giraffe*:*GiraffeReference*:CliDocs.*}"
if [ -z "${SQE_DATA_DIR:-}" ] && [ -d ../shared/data ]; then
  SQE_DATA_DIR="$(cd ../shared/data && pwd)"
fi
export SQE_DATA_DIR="${SQE_DATA_DIR:-}"

t0=$(date +%s)
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g $sanitize" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g $sanitize" \
  -DCMAKE_EXE_LINKER_FLAGS="$sanitize" -DCMAKE_SHARED_LINKER_FLAGS="$sanitize" \
  -DSQE_BUILD_EXAMPLES=OFF -DSQE_BUILD_BENCHMARKS=OFF >/dev/null
# The CLI tests run the program, so it is built (and sanitized) too.
cmake --build build-asan -j "$jobs" --target sqe_tests sqe_cli
t1=$(date +%s)
echo "run-sanitizers: build $((t1 - t0)) s"

export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export LSAN_OPTIONS="suppressions=$root/scripts/sanitizers.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
echo "run-sanitizers: sqe_tests --gtest_filter=$filter (SQE_DATA_DIR=${SQE_DATA_DIR:-unset})"
./build-asan/tests/sqe_tests --gtest_filter="$filter" --gtest_brief=1
t2=$(date +%s)
echo "run-sanitizers: sanitized unit tests $((t2 - t1)) s"

clangxx="$(command -v clang++ || true)"
if [ -z "$clangxx" ]; then
  echo "run-sanitizers: clang++ not found; the fuzzing run and the corpus replay are skipped"
  exit 0
fi
if ! echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' |
    "$clangxx" -x c++ -fsanitize=fuzzer - -o /dev/null 2>/dev/null; then
  echo "run-sanitizers: $clangxx has no libFuzzer runtime; the fuzzing run and the corpus replay are skipped"
  exit 0
fi
CXX="$clangxx" CC="$(command -v clang || echo cc)" cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSQE_BUILD_FUZZERS=ON -DSQE_BUILD_TESTS=OFF -DSQE_BUILD_EXAMPLES=OFF -DSQE_BUILD_BENCHMARKS=OFF \
  -DSQE_BUILD_CLI=OFF -DSQE_WITH_RENDER=OFF >/dev/null
cmake --build build-fuzz -j "$jobs" --target sqe_fuzz_mesh_readers
fuzzer=./build-fuzz/fuzz/sqe_fuzz_mesh_readers
seeds=build-fuzz/seeds
corpus=build-fuzz/corpus  # what earlier runs found; kept between runs in this folder
python3 fuzz/make_seeds.py "$seeds" >/dev/null
mkdir -p "$corpus" build-fuzz/artifacts
t3=$(date +%s)
# Replay: every kept input once (a crash found earlier and not fixed fails here).
"$fuzzer" -runs=0 -rss_limit_mb=2048 -timeout=10 "$corpus" "$seeds" 2>&1 | tail -n 3
"$fuzzer" -max_total_time="$fuzz_seconds" -rss_limit_mb=2048 -timeout=10 -max_len=4096 \
  -artifact_prefix=build-fuzz/artifacts/ -print_final_stats=1 "$corpus" "$seeds" 2>&1 | tail -n 12
t4=$(date +%s)
echo "run-sanitizers: fuzz build $((t3 - t2)) s, replay and ${fuzz_seconds} s fuzzing $((t4 - t3)) s; total $((t4 - t0)) s"
