#!/bin/sh
# Installs the Khronos glTF validator (npm package gltf-validator) into a project-local folder,
# for the glTF validation test: scripts/install-gltf-validator.sh PREFIX (default build/gltf-validator).
# Needs node and npm (Debian: nodejs npm) and the npm registry; exits non-zero, saying why, without.
set -eu
prefix=${1:-build/gltf-validator}
command -v node > /dev/null 2>&1 || { echo "node is absent: cannot run gltf-validator" >&2; exit 1; }
command -v npm > /dev/null 2>&1 || { echo "npm is absent: cannot install gltf-validator" >&2; exit 1; }
mkdir -p "$prefix"
npm install --prefix "$prefix" --no-audit --no-fund --no-save --loglevel=error gltf-validator@2
test -f "$prefix/node_modules/gltf-validator/package.json"
