#!/usr/bin/env bash
# Install dependencies, build, and run the whole test suite. Tests that read real meshes use
# SQE_DATA_DIR (default: ../shared/data beside the repository) and skip, saying why, without it.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
if [ -z "${SQE_DATA_DIR:-}" ] && [ -d ../shared/data ]; then
  SQE_DATA_DIR="$(cd ../shared/data && pwd)"
fi
export SQE_DATA_DIR="${SQE_DATA_DIR:-}"
echo "run-tests: SQE_DATA_DIR=${SQE_DATA_DIR:-(unset: data-driven tests skip)}"
# Two test processes at a time: every test writes into its own folder of build/tests/tmp.
ctest --test-dir build --output-on-failure --timeout 600 -j2
# The kept fuzzing corpus replayed and two minutes of fuzzing the readers (skipped, saying so,
# without clang's libFuzzer).
./scripts/run-fuzz.sh
