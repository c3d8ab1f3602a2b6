#!/usr/bin/env bash
# `pip install .` of the Python package into a fresh virtual environment (--system-site-packages,
# for Debian's numpy and scipy), offline, packing the module of the build folder BUILD (no second
# build), then `import sqe` from another folder: the package, its version, py.typed and stubs,
# and a small deformation.
#   pip_install.sh PYTHON SOURCE BUILD WORK VERSION
set -euo pipefail
python="$1" source="$2" build="$3" work="$4" version="$5"
if ! "$python" -c "import venv, ensurepip" 2>/dev/null; then
  echo "pip_install: no venv/ensurepip for $python (Debian: python3-venv); skipped"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work/elsewhere"
"$python" -m venv --system-site-packages "$work/venv"
# pip builds in the source tree; the wheel's intermediate files go below the build folder.
cd "$source"
SQE_BUILD_DIR="$build" "$work/venv/bin/python" -m pip install --no-build-isolation --no-index \
  --no-cache-dir --disable-pip-version-check -q . >"$work/pip.log" 2>&1 || { cat "$work/pip.log"; exit 1; }
cd "$work/elsewhere"
PYTHONPATH= "$work/venv/bin/python" - "$work/venv" "$version" <<'PY'
import os, sys
import numpy as np
import sqe

venv, version = sys.argv[1:3]
package = os.path.dirname(sqe.__file__)
assert package.startswith(venv), "sqe imported from %s, not the environment %s" % (package, venv)
assert sqe.__version__ == version, (sqe.__version__, version)
for name in ("py.typed", "_sqe.pyi", "__init__.py"):
    assert os.path.isfile(os.path.join(package, name)), name + " missing from " + package
assert os.path.dirname(sqe._sqe.__file__) == package, sqe._sqe.__file__
V = np.array([[0., 0.], [1., 0.], [0., 1.], [1., 1.]])
F = np.array([[0, 1, 2], [1, 3, 2]])
U, report = sqe.deform(V, F, [0, 3], [[0., 0.], [2., 2.]])
assert np.allclose(U, 2 * V), U
if hasattr(sqe, "render"):  # the figures' drawing is a module the wheel carries beside the parts
    sqe.render("pip_render.png", V, F)
    with open("pip_render.png", "rb") as png:
        assert png.read(8) == b"\x89PNG\r\n\x1a\n", "pip_render.png is no PNG"
print("pip_install: sqe %s from %s, a deformation ok (%s)" % (sqe.__version__, package, sorted(os.listdir(package))))
PY
