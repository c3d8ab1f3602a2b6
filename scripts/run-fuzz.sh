#!/usr/bin/env bash
# A replay of the kept fuzzing corpora and a short libFuzzer run of every reader (with
# validate_mesh), the handle-file parser, the handle path files and the run files (fuzz/README.md),
# when clang with its libFuzzer runtime is present; says so and skips otherwise. Part of the test command (scripts/run-tests.sh). Build folder: build-fuzz
# (clang, only the reader sources: 1-5 min).
#
#   scripts/run-fuzz.sh                      # replay + SQE_FUZZ_SECONDS (default 120) of fuzzing
#   SQE_FUZZ_SECONDS=600 scripts/run-fuzz.sh
#   SQE_FUZZ_SLOW=1 scripts/run-fuzz.sh       # also the text inputs with -max_len=20000000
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
cmake --build build-fuzz -j "$jobs" --target sqe_fuzz_mesh_readers sqe_fuzz_text_inputs >/dev/null
seeds=build-fuzz/seeds
python3 fuzz/make_seeds.py "$seeds" >/dev/null
mkdir -p build-fuzz/artifacts
t1=$(date +%s)
# fuzz TARGET KEPT_CORPUS MAX_LEN SECONDS EXTRA_CORPORA...: replay every kept input once (the
# tree's corpus, earlier runs', the seeds), so a crash found earlier and not fixed fails here;
# then fuzz. Either failing fails the script.
status=0
fuzz() {
  local target="$1" kept="$2" max_len="$3" seconds="$4"
  shift 4
  local fuzzer="./build-fuzz/fuzz/$target" found="build-fuzz/corpus_$target" log="build-fuzz/$target.log"
  mkdir -p "$found"
  "$fuzzer" -runs=0 -rss_limit_mb=2048 -timeout=10 -artifact_prefix=build-fuzz/artifacts/ \
    "$found" "$kept" "$@" >"$log" 2>&1 || status=$?
  if [ "$status" -eq 0 ]; then
    "$fuzzer" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -max_len="$max_len" \
      -artifact_prefix=build-fuzz/artifacts/ -print_final_stats=1 "$found" "$kept" "$@" >>"$log" 2>&1 || status=$?
  fi
  grep -E "^(stat::number_of_executed_runs|stat::peak_rss_mb|Done)" "$log" || true
  if [ "$status" -ne 0 ]; then
    tail -n 40 "$log"
    echo "run-fuzz: $target FAILED (exit $status); the input is in build-fuzz/artifacts/, the log in $log"
    exit 1
  fi
}
fuzz sqe_fuzz_mesh_readers fuzz/corpus 4096 "$fuzz_seconds" "$seeds"
fuzz sqe_fuzz_text_inputs fuzz/corpus_text 4096 "$fuzz_seconds"
# Size-driven findings (the 16 MB run-file limit, 1 MiB lines) need large inputs: slow, on request.
if [ -n "${SQE_FUZZ_SLOW:-}" ]; then
  fuzz sqe_fuzz_text_inputs fuzz/corpus_text 20000000 "$fuzz_seconds"
fi
t2=$(date +%s)
echo "run-fuzz: build $((t1 - t0)) s, replays and ${fuzz_seconds} s of fuzzing per target $((t2 - t1)) s"
