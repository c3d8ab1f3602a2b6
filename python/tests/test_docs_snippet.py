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
    # The page's pictures of the tutorial are the PNGs its blocks write (docs/images/NAME.png from
    # NAME.png), each committed beside the page.
    with open(os.path.join(ROOT, page)) as f:
        pictures = re.findall(r"\(images/(python_[\w.]+\.png)\)", f.read())
    for name in pictures:
        assert (tmp_path / name).is_file(), f"{page} shows images/{name}, which no block writes"
        assert os.path.isfile(os.path.join(ROOT, "docs", "images", name)), f"docs/images/{name} is not committed"
    if page == "docs/python.md":
        assert len(pictures) >= 5  # planar, surface, tets, parametrisation, flow
