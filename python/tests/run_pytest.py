"""Runs one pytest file; exits 77 (ctest: skipped) when pytest or numpy/scipy are missing."""
import sys

try:
    import numpy  # noqa: F401
    import pytest
    import scipy.sparse  # noqa: F401
except ImportError as missing:
    print(f"skipped: {missing} (Debian: apt-get install python3-pytest python3-numpy python3-scipy)")
    sys.exit(77)

sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", *sys.argv[1:]]))
