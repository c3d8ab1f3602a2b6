"""Runs every ```python block of docs/python.md and the README's Python block, in order, in one
namespace per page (the docs' examples must work as printed)."""
import os
import re

import pytest

ROOT = os.environ.get("SQE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def python_blocks(page):
    with open(os.path.join(ROOT, page)) as f:
        return re.findall(r"^```python\n(.*?)^```$", f.read(), flags=re.S | re.M)


@pytest.mark.parametrize("page", ["docs/python.md", "README.md"])
def test_python_blocks_run(page, tmp_path, monkeypatch):
    blocks = python_blocks(page)
    assert blocks, f"{page} has no python block"
    monkeypatch.chdir(tmp_path)  # the snippets write files
    namespace = {}
    for block in blocks:
        exec(compile(block, page, "exec"), namespace)
