"""Issue 23: the REPL's loop tells an overrun above the prompt, once, naming the signal
that cost most, and `,stats` shows it (a real loop at a high rate: a slow test)."""

from __future__ import annotations

import re
import time

import pytest

from grl.interactive import Session

pytestmark = pytest.mark.slow

HEAVY = "(define-input big (make-vector 1000000 1.0))\n(define-signal bs (vector-reduce + 0 big))"
TOLD = re.compile(r"^cycle \d+ took [\d.]+ ms at 5000 Hz: most of it in bs$")


@pytest.fixture
def heavy():
    """A session at 5 kHz running nothing yet, with the heavy program defined; what it
    writes is `heavy.out`."""
    out: list[str] = []
    s = Session(hz=5000.0, write=out.append, run=False)
    s.out = out
    s.handle(HEAVY)
    yield s
    s.close()


def test_the_loop_tells_an_overrun_once_and_stats_shows_it(heavy):
    out = heavy.out
    heavy.handle(",run")
    deadline = time.monotonic() + 10.0
    while not any(TOLD.match(line) for line in out) and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.2)  # more cycles, which overrun too
    heavy.handle(",pause")
    told = [line for line in out if line.startswith("cycle ")]
    assert len(told) == 1 and TOLD.match(told[0]), out
    del out[:]
    heavy.handle(",stats")
    stats = "\n".join(out)
    assert re.search(r"overruns: \d+ cycles took longer than their period", stats), stats
    assert f"  told: {told[0]}" in stats


def test_stepped_cycles_are_not_overruns(heavy):
    heavy.handle(",step 3")
    assert not [line for line in heavy.out if line.startswith("cycle ") and "took" in line]
    del heavy.out[:]
    heavy.handle(",stats")
    assert "overruns: none (no cycle took longer than its period)" in heavy.out
