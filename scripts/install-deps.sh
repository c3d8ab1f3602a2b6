#!/usr/bin/env bash
# Installs the Debian 12 packages sqe needs to build, test and benchmark. Idempotent: does
# nothing when everything is installed already. Needs root (or sudo).
set -euo pipefail
packages=(
  cmake make g++ pkg-config
  libeigen3-dev        # Eigen 3.4
  libsuitesparse-dev   # CHOLMOD
  petsc-dev openmpi-bin  # the petsc backend (PETSc 3.18 with MUMPS, hypre, PT-Scotch) and mpirun for its tests
  libtbb-dev           # oneTBB
  libceres-dev         # Ceres Solver (nonlinear references)
  libgtest-dev         # GoogleTest
  libbenchmark-dev     # Google Benchmark
  libcairo2-dev        # PNG / SVG figures
  fonts-dejavu-core    # the figures' sans-serif font (the tests check where its text lands)
  libcli11-dev         # the program's command line (CLI11, header-only)
  nlohmann-json3-dev   # the program's run files and reports
  libfmt-dev           # the program's messages
  libspdlog-dev        # the program's notes and progress
  pybind11-dev python3-pybind11  # the Python module (import sqe)
  python3-numpy python3-scipy    # its arrays and sparse matrices
  python3-pytest                 # its tests
  python3-nbclient python3-nbconvert python3-ipykernel  # the test that runs examples/python_tutorial.ipynb
  python3-meshio                 # the tests that read our outputs back with an independent reader
  libtinygltf-dev                # reads the .glb files back in the tests (an independent reader)
  libcgal-dev                    # benchmark only: the CGAL peer comparison (bench/bench_cgal_peer.cpp, header-only)
  doxygen                        # the API reference (target sqe_api_docs, test api_docs)
  python3-pip python3-venv python3-setuptools python3-wheel  # pip install . (pyproject.toml, setup.py) and its test
  dpkg-dev file                  # cpack -G DEB: dpkg-shlibdeps finds the packages' dependencies
  libcpp-httplib-dev             # sqe edit: its local HTTP server (cpp-httplib)
  libjs-three                    # sqe edit: three.js, built into the program (the page works offline)
  chromium                       # the sqe edit browser test: a real browser, headless
)
# node and npm drive the test clients of tests/node (puppeteer-core, the glTF validator). A machine
# that has node from elsewhere (NodeSource) keeps it: Debian's npm would conflict with it.
command -v node >/dev/null || packages+=(nodejs)
command -v npm >/dev/null || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
else
  if [ -n "$sudo" ] && ! command -v sudo >/dev/null; then
    echo "install-deps: need root to install: ${missing[*]}" >&2
    exit 1
  fi
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# The tests' node clients, at the versions of tests/node/package-lock.json. Without the npm
# registry the tests that need them skip, saying so; the build does not need them.
node_dir="$(cd "$(dirname "$0")/../tests/node" && pwd)"
if [ ! -d "$node_dir/node_modules/puppeteer-core" ] || [ ! -d "$node_dir/node_modules/gltf-validator" ]; then
  echo "install-deps: npm ci in tests/node"
  (cd "$node_dir" && timeout 600 npm ci --no-audit --no-fund --loglevel=error) ||
    echo "install-deps: npm ci failed: the browser and glTF validator tests will skip" >&2
fi
