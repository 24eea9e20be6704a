"""A notebook records with `,record FILE.mcap`: Jupyter's interrupt (SIGINT to the
kernel's whole process group, the recording's writer too) stops a cell, not the
recording; `,record stop` (or the kernel's shutdown) finishes it. Read back with `mcap`."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

from .conftest import TIMEOUT, run, start, stop, text

pytestmark = pytest.mark.slow
WALL_FOLLOW = Path(__file__).resolve().parents[2] / "examples" / "wall-follow.grl"


def messages(path) -> tuple[dict, list[int]]:
    """The file's metadata and the cycle of each /grl/outputs/base message."""
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        reader = make_reader(f)
        cycles = [
            json.loads(m.data)["cycle"]
            for _, _, m in reader.iter_messages(topics=["/grl/outputs/base"])
        ]
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    return metadata, cycles


@pytest.mark.parametrize("end", [",record stop", "shutdown"])
def test_an_interrupt_leaves_the_recording_going(jupyter_home, tmp_path, end):
    path = tmp_path / "notebook.mcap"
    km, kc = start("grl")
    try:
        reply, out = run(kc, f",load {WALL_FOLLOW}\n,sim corridor")
        assert "driven by base" in text(out), text(out)
        reply, out = run(kc, f",record {path}\n,run")
        assert reply["status"] == "ok" and f"recording to {path}" in text(out), text(out)
        msg_id = kc.execute("(let loop () (loop))", stop_on_error=False)
        time.sleep(1.0)
        km.interrupt_kernel()  # to the kernel's process group
        reply = kc.get_shell_msg(timeout=TIMEOUT)
        assert reply["parent_header"]["msg_id"] == msg_id
        assert "interrupted" in reply["content"]["evalue"]
        time.sleep(1.0)  # the loop and the recording go on
        if end == ",record stop":
            reply, out = run(kc, ",record stop")
            assert reply["status"] == "ok" and f"recorded to {path}" in text(out), text(out)
    finally:
        stop(km, kc)
    metadata, cycles = messages(path)
    first = cycles[0]  # the loop ran before ,record: from the next cycle on, every one
    assert cycles == list(range(first, first + len(cycles))) and len(cycles) > 20
    assert metadata["grl.end"]["cycles"] == str(first + len(cycles))  # the session's count
