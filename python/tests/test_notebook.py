"""examples/python_tutorial.ipynb runs (nbclient, a python3 kernel with the module on its path),
holds the code of docs/python.md's tutorial, shows its five figures and prints what the same
calls give here. Skipped without nbclient / nbformat / ipykernel (Debian: python3-nbclient
python3-nbconvert python3-ipykernel)."""
import os
import re

import pytest

import sqe

nbformat = pytest.importorskip("nbformat", reason="nbformat missing (Debian: python3-nbformat)")
nbclient = pytest.importorskip("nbclient", reason="nbclient missing (Debian: python3-nbclient)")
pytest.importorskip("ipykernel", reason="ipykernel missing (Debian: python3-ipykernel)")

ROOT = os.environ.get("SQE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
NOTEBOOK = os.path.join(ROOT, "examples", "python_tutorial.ipynb")


def test_the_notebook_is_the_tutorial():
    with open(os.path.join(ROOT, "docs", "python.md")) as f:
        page = f.read()
    tutorial = page[page.index("## A tutorial"):page.index("### Your own energy")]
    blocks = [b.rstrip() for b in re.findall(r"^```python\n(.*?)^```$", tutorial, flags=re.S | re.M)]
    code = [c.source.split("\nfrom IPython.display import")[0].rstrip()
            for c in nbformat.read(NOTEBOOK, as_version=4).cells if c.cell_type == "code"]
    assert code == blocks, "examples/python_tutorial.ipynb and docs/python.md's tutorial differ"


def test_the_notebook_runs(tmp_path):
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(notebook, timeout=300, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    outputs = [o for c in notebook.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    images = [o for o in outputs if o.output_type == "display_data" and "image/png" in o.data]
    assert len(images) == 5
    text = "".join(o.text for o in outputs if o.output_type == "stream")
    V, F = sqe.planar_grid(16, 4, 4.0, 1.0)
    handles, targets = sqe.select(V, F, "fixed box 0 0 0 1\nmoved box 4 0 4 1 rotate 150 about 4 0.5")
    _, searched = sqe.deform(V, F, handles, targets, energy="arap", beta="auto")
    assert f"beta auto -> {searched['beta']:.4g} (flip-free" in text
    assert (tmp_path / "python_flow.png").is_file()
