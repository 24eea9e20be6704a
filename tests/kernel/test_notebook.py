"""examples/tour.ipynb, executed by nbclient in the GRL kernel, gives what it shows."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from .conftest import TIMEOUT

nbformat = pytest.importorskip("nbformat", reason="needs nbformat (the test extra)")
nbclient = pytest.importorskip("nbclient", reason="needs nbclient (the test extra)")

TOUR = Path(__file__).parents[2] / "examples" / "tour.ipynb"


def shown(cell) -> list[tuple[str, tuple, str]]:
    """A cell's outputs: their kind, mime types and the text a reader compares."""
    out = []
    for o in cell.get("outputs", []):
        data = dict(o.get("data", {}))
        if not shutil.which("dot"):  # without Graphviz, ,show --dot gives the DOT text only
            data.pop("image/svg+xml", None)
            if o.get("text", "").startswith("Graphviz is not installed"):
                continue
        words = o.get("text", "") if o["output_type"] == "stream" else o.get("evalue", "")
        out.append((o["output_type"], tuple(sorted(data)), words))
    return out


def test_the_tour_runs_and_shows_what_it_stores(jupyter_home):
    stored = nbformat.read(TOUR, as_version=4)
    fresh = nbformat.read(TOUR, as_version=4)
    nbclient.NotebookClient(
        fresh,
        timeout=TIMEOUT,
        kernel_name="grl",
        resources={"metadata": {"path": str(TOUR.parent)}},
    ).execute()
    code = [(a, b) for a, b in zip(stored.cells, fresh.cells) if a.cell_type == "code"]
    # the first cell pauses the loop, which ran a varying number of cycles till then
    for old, new in code[1:]:
        assert shown(new) == shown(old), old.source
    kinds = {k for _, new in code for o in new.outputs for k in o.get("data", {})}
    assert {"image/png", "text/html", "text/plain"} <= kinds
    errors = [new for _, new in code if any(o["output_type"] == "error" for o in new.outputs)]
    assert [e.metadata.get("tags") for e in errors] == [["raises-exception"]]
