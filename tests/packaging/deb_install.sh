#!/usr/bin/env bash
# The Debian packages of the build folder BUILD (cpack -G DEB: sqe and sqe-dev, no second build)
# installed with apt-get, `sqe --version` and `sqe demo` run from /usr/bin, the consumer project
# built against /usr, then the packages removed again so the machine is left as it was. Needs root
# and apt-get; skips (exit 77) saying why otherwise, or when sqe is installed already.
#   deb_install.sh SOURCE BUILD WORK VERSION
set -euo pipefail
source="$1" build="$2" work="$3" version="$4"
skip() { echo "deb_install: $1; skipped"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "not root (apt-get install needs it)"
for tool in apt-get dpkg dpkg-deb dpkg-shlibdeps cpack; do
  command -v "$tool" >/dev/null || skip "no $tool (Debian: apt, dpkg-dev, cmake)"
done
for package in sqe sqe-dev; do
  if dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "ok installed"; then
    skip "the package $package is installed already (this test installs and removes its own)"
  fi
done
rm -rf "$work"
mkdir -p "$work"
t0=$(date +%s.%N)
(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/packages" >"$work/cpack.log" 2>&1) \
  || { cat "$work/cpack.log"; exit 1; }
runtime="$work/packages/sqe_${version}_$(dpkg --print-architecture).deb"
dev="$work/packages/sqe-dev_${version}_$(dpkg --print-architecture).deb"
for deb in "$runtime" "$dev"; do
  [ -f "$deb" ] || { ls -l "$work/packages"; echo "deb_install: no $deb"; exit 1; }
  echo "deb_install: $(basename "$deb"): $(stat -c %s "$deb") bytes"
  dpkg-deb -f "$deb" Package Version Depends | sed 's/^/  /'
done
dpkg-deb -c "$runtime" >"$work/runtime.list"
dpkg-deb -c "$dev" >"$work/dev.list"
grep -q "/usr/bin/sqe$" "$work/runtime.list" || { echo "deb_install: no /usr/bin/sqe in $runtime"; exit 1; }
# /usr/bin/sqe is the launcher; the program (every command) is libsqe_program, which it loads.
for part in mesh operators solve backends energies io apps program; do
  grep -q "/usr/lib/libsqe_$part.so.[0-9.]* ->" "$work/runtime.list" || { echo "deb_install: no libsqe_$part in $runtime"; exit 1; }
done
# The petsc backend is a module the program loads from its library folder (not a link of it).
petsc_module=""
editor_module=""
if ls "$build"/backends/libsqe_backend_petsc.so.* >/dev/null 2>&1; then
  petsc_module=yes
  grep -q "/usr/lib/libsqe_backend_petsc.so.[0-9.]* ->" "$work/runtime.list" || { echo "deb_install: no petsc module in $runtime"; exit 1; }
fi
# So is the editor's web server (cpp-httplib, OpenSSL), loaded by libsqe_editor.
if ls "$build"/framework/editor/libsqe_editor_http.so.* >/dev/null 2>&1; then
  grep -q "/usr/lib/libsqe_editor_http.so.[0-9.]* ->" "$work/runtime.list" || { echo "deb_install: no editor server module in $runtime"; exit 1; }
  editor_module=yes
fi
# And the drawing (Cairo), loaded by libsqe_render on the first figure.
render_module=""
if ls "$build"/framework/render/libsqe_render_cairo.so.* >/dev/null 2>&1; then
  grep -q "/usr/lib/libsqe_render_cairo.so.[0-9.]* ->" "$work/runtime.list" || { echo "deb_install: no drawing module in $runtime"; exit 1; }
  render_module=yes
fi
grep -q "/usr/include/sqe/version.h$" "$work/dev.list" || { echo "deb_install: no headers in $dev"; exit 1; }
grep -q "/usr/lib/cmake/sqe/sqeConfig.cmake$" "$work/dev.list" || { echo "deb_install: no CMake package in $dev"; exit 1; }
t1=$(date +%s.%N)

remove() { apt-get remove -y -qq -o DPkg::Lock::Timeout=300 sqe-dev sqe >"$work/remove.log" 2>&1 || cat "$work/remove.log"; }
trap remove EXIT
export DEBIAN_FRONTEND=noninteractive
apt-get install -y -qq --no-install-recommends -o DPkg::Lock::Timeout=300 "$runtime" "$dev" >"$work/install.log" 2>&1 \
  || { cat "$work/install.log"; exit 1; }
t2=$(date +%s.%N)

# The installed program, its libraries from /usr, not from the build folder.
env -u LD_LIBRARY_PATH /usr/bin/sqe --version
program_library=$(ls /usr/lib/libsqe_program.so.* | head -n 1)
for library in $(ldd /usr/bin/sqe "$program_library" | awk '/libsqe_/ { print $3 }'); do
  case "$(readlink -f "$library")" in
    /usr/lib/*) ;;
    *) echo "deb_install: /usr/bin/sqe loads $library, not one of /usr/lib"; exit 1 ;;
  esac
done
ldd "$program_library" | grep -q "libsqe_apps" || { echo "deb_install: $program_library does not link the sqe parts"; exit 1; }
# The installed modules load (their dependencies resolve from /usr) and have their entries.
if [ -n "$editor_module" ]; then
  python3 -c "import ctypes; ctypes.CDLL('/usr/lib/libsqe_editor_http.so.$version').sqe_editor_http_module" \
    || { echo "deb_install: /usr/lib/libsqe_editor_http.so.$version does not load"; exit 1; }
fi
if [ -n "$render_module" ]; then
  python3 -c "import ctypes; ctypes.CDLL('/usr/lib/libsqe_render_cairo.so.$version').sqe_render_cairo_module" \
    || { echo "deb_install: /usr/lib/libsqe_render_cairo.so.$version does not load"; exit 1; }
fi
(cd "$work" && /usr/bin/sqe demo --out-dir demo >"$work/demo.log" 2>&1) || { cat "$work/demo.log"; exit 1; }
ls "$work/demo" | grep -q . || { echo "deb_install: sqe demo wrote nothing"; exit 1; }
find "$work/demo" -name "*.png" | grep -q . || { echo "deb_install: sqe demo drew no figure"; exit 1; }
if [ -n "$petsc_module" ]; then
  (cd "$work" && /usr/bin/sqe demo --solver petsc --out-dir demo_petsc >"$work/demo_petsc.log" 2>&1) \
    || { cat "$work/demo_petsc.log"; exit 1; }
  grep -q '"solver": "petsc"' "$work/demo_petsc/bar_beta0.4.json" || { echo "deb_install: the petsc demo did not solve with petsc"; exit 1; }
fi
grep -rq --include=*.json "\"version\": \"$version\"" "$work/demo" || { echo "deb_install: no version $version in the demo's reports"; exit 1; }
cmake -DSOURCE_DIR="$source/examples/consumer" -DWORK_DIR="$work/consumer" -DPREFIX=/usr \
  -P "$source/tests/consumer_project.cmake"
t3=$(date +%s.%N)
remove
trap - EXIT
for package in sqe sqe-dev; do
  if dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "ok installed"; then
    echo "deb_install: $package is still installed after apt-get remove"; exit 1
  fi
done
[ ! -e /usr/bin/sqe ] || { echo "deb_install: /usr/bin/sqe left behind"; exit 1; }
t4=$(date +%s.%N)
awk -v a="$t0" -v b="$t1" -v c="$t2" -v d="$t3" -v e="$t4" 'BEGIN {
  printf "deb_install: cpack %.1f s, apt-get install %.1f s, demo + consumer %.1f s, remove %.1f s\n", b - a, c - b, d - c, e - d }'
