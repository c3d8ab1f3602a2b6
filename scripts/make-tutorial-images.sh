#!/bin/sh
# Regenerates the pictures of docs/tutorial.md (docs/images/tutorial_*.png): runs the tutorial's
# test, which runs the page's commands on its generated meshes, and copies the figures they wrote.
# Usage: scripts/make-tutorial-images.sh [BUILD_DIR]   (default: build; configured already)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$root/build"}
cmake --build "$build" --target sqe_cli_tests
SQE_TUTORIAL_IMAGES="$root/docs/images" "$build/tests/sqe_cli_tests" --gtest_filter='Tutorial.*'
ls -l "$root"/docs/images/tutorial_*.png
