#!/usr/bin/env bash
# A replay of the kept fuzzing corpus and a short libFuzzer run of every reader and of the
# handle-file parser (fuzz/README.md), when clang with its libFuzzer runtime is present; says so
# and skips otherwise. Part of the test command (scripts/run-tests.sh). Build folder: build-fuzz
# (clang, only the reader sources: 1-5 min).
#
#   scripts/run-fuzz.sh                      # replay + SQE_FUZZ_SECONDS (default 120) of fuzzing
#   SQE_FUZZ_SECONDS=600 scripts/run-fuzz.sh
#
# A crash, a timeout (10 s per input) or running out of memory (2 GB) fails the script; the
# input is left in build-fuzz/artifacts/ (keep it as a regression test, fuzz/README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"
fuzz_seconds="${SQE_FUZZ_SECONDS:-120}"

clangxx="$(command -v clang++ || true)"
if [ -z "$clangxx" ]; then
  echo "run-fuzz: clang++ not found; the fuzzing run and the corpus replay are skipped"
  exit 0
fi
if ! echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' |
    "$clangxx" -x c++ -fsanitize=fuzzer - -o /dev/null 2>/dev/null; then
  echo "run-fuzz: $clangxx has no libFuzzer runtime; the fuzzing run and the corpus replay are skipped"
  exit 0
fi
t0=$(date +%s)
CXX="$clangxx" CC="$(command -v clang || echo cc)" cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSQE_BUILD_FUZZERS=ON -DSQE_BUILD_TESTS=OFF -DSQE_BUILD_EXAMPLES=OFF -DSQE_BUILD_BENCHMARKS=OFF \
  -DSQE_BUILD_CLI=OFF -DSQE_WITH_RENDER=OFF -DSQE_BUILD_PYTHON=OFF >/dev/null
cmake --build build-fuzz -j "$jobs" --target sqe_fuzz_mesh_readers >/dev/null
fuzzer=./build-fuzz/fuzz/sqe_fuzz_mesh_readers
seeds=build-fuzz/seeds
found=build-fuzz/corpus  # what this machine's earlier runs added
python3 fuzz/make_seeds.py "$seeds" >/dev/null
mkdir -p "$found" build-fuzz/artifacts
t1=$(date +%s)
# Replay: every kept input once (the tree's corpus, earlier runs', the seeds); a crash found
# earlier and not fixed fails here. Then fuzz; either failing fails the script.
log=build-fuzz/fuzz.log
status=0
"$fuzzer" -runs=0 -rss_limit_mb=2048 -timeout=10 -artifact_prefix=build-fuzz/artifacts/ \
  "$found" fuzz/corpus "$seeds" >"$log" 2>&1 || status=$?
if [ "$status" -eq 0 ]; then
  "$fuzzer" -max_total_time="$fuzz_seconds" -rss_limit_mb=2048 -timeout=10 -max_len=4096 \
    -artifact_prefix=build-fuzz/artifacts/ -print_final_stats=1 "$found" fuzz/corpus "$seeds" >>"$log" 2>&1 || status=$?
fi
grep -E "^(stat::number_of_executed_runs|stat::peak_rss_mb|Done)" "$log" || true
if [ "$status" -ne 0 ]; then
  tail -n 40 "$log"
  echo "run-fuzz: FAILED (exit $status); the input is in build-fuzz/artifacts/, the log in $log"
  exit 1
fi
t2=$(date +%s)
echo "run-fuzz: build $((t1 - t0)) s, replay and ${fuzz_seconds} s of fuzzing $((t2 - t1)) s"
