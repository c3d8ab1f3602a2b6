"""`pip install .`: the Python package sqe, built by CMake (metadata in pyproject.toml).

Offline on Debian 12 after scripts/install-deps.sh:

    pip install --no-build-isolation .                        # configures and builds the module
    SQE_BUILD_DIR=build pip install --no-build-isolation .    # packs the module of an existing build

Without SQE_BUILD_DIR the module is built in build/pip (static parts, no program, tests or
examples) for the interpreter running pip, with the extra configure arguments in SQE_CMAKE_ARGS
(e.g. "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"). With SQE_BUILD_DIR, that build folder must have
been built for an interpreter of the same ABI (the extension's suffix is checked); nothing is
compiled. Either
way `cmake --install --component python` stages the package sqe/ (the extension, __init__.py,
py.typed, _sqe.pyi and, in a shared build, the libraries it links), which becomes the wheel.
"""
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Distribution, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


def project_version():
    text = open(os.path.join(ROOT, "CMakeLists.txt")).read()
    match = re.search(r"project\(sqe VERSION (\d+\.\d+\.\d+)", text)
    if not match:
        sys.exit("setup.py: no 'project(sqe VERSION X.Y.Z' in CMakeLists.txt")
    return match.group(1)


def run(command):
    print("setup.py: " + " ".join(command), flush=True)
    subprocess.run(command, check=True)


def configure_and_build(build_dir):
    run(["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release", "-DBUILD_SHARED_LIBS=OFF",
         "-DSQE_BUILD_PYTHON=ON", "-DSQE_BUILD_CLI=OFF", "-DSQE_BUILD_TESTS=OFF", "-DSQE_BUILD_EXAMPLES=OFF",
         "-DSQE_BUILD_BENCHMARKS=OFF", "-DPython3_EXECUTABLE=" + sys.executable]
        + shlex.split(os.environ.get("SQE_CMAKE_ARGS", "")))
    run(["cmake", "--build", build_dir, "--target", "sqe_python", "-j", str(os.cpu_count() or 1)])


def staged_package(build_dir, staging):
    """Installs the component python of build_dir into staging; returns the folder sqe/."""
    shutil.rmtree(staging, ignore_errors=True)
    run(["cmake", "--install", build_dir, "--component", "python", "--prefix", staging])
    for folder, _, files in os.walk(staging):
        if "__init__.py" in files and os.path.basename(folder) == "sqe":
            return folder
    sys.exit("setup.py: cmake --install of %s staged no package sqe/ (built with SQE_BUILD_PYTHON=ON?)" % build_dir)


def flatten_symlinks(package):
    """A wheel stores no symbolic links: each library keeps the name the loader asks for (its
    SONAME, the link) and the versioned file it pointed to goes."""
    for name in sorted(os.listdir(package)):
        link = os.path.join(package, name)
        if os.path.islink(link):
            target = os.path.realpath(link)
            os.unlink(link)
            shutil.move(target, link)


class BuildWithCMake(build_ext):
    """The extension: CMake builds it (or built it), `setup.py` copies the staged package."""

    def run(self):
        build_dir = os.environ.get("SQE_BUILD_DIR")
        if build_dir:
            build_dir = os.path.abspath(build_dir)
        else:
            build_dir = os.path.join(ROOT, "build", "pip")
            configure_and_build(build_dir)
        package = staged_package(build_dir, os.path.join(self.build_temp, "staging"))
        flatten_symlinks(package)
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        if not os.path.exists(os.path.join(package, "_sqe" + suffix)):
            found = [n for n in os.listdir(package) if n.startswith("_sqe")]
            sys.exit("setup.py: %s has %s, not _sqe%s for %s: build it for this interpreter "
                     "(-DPython3_EXECUTABLE=...) or leave SQE_BUILD_DIR unset" % (build_dir, found, suffix, sys.executable))
        target = os.path.join(self.build_lib, "sqe")
        shutil.rmtree(target, ignore_errors=True)
        shutil.copytree(package, target)


class BinaryDistribution(Distribution):
    """The wheel holds an extension: platform-specific, installed into platlib."""

    def has_ext_modules(self):
        return True


# setuptools' own intermediate files (build/lib..., build/bdist...) go below the CMake build folder.
build_base = os.path.join(os.environ.get("SQE_BUILD_DIR") or os.path.join(ROOT, "build", "pip"), "wheel")
setup(version=project_version(), packages=[], py_modules=[], distclass=BinaryDistribution,
      cmdclass={"build_ext": BuildWithCMake}, options={"build": {"build_base": build_base}})
