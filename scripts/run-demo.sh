#!/usr/bin/env bash
# The main job: install dependencies, build, and run the built-in demo (ASAP on a generated bar,
# beta in {0, 0.2, 0.4}), writing meshes and JSON reports to ./sqe-demo.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
./build/cli/sqe demo --out-dir sqe-demo "$@"
