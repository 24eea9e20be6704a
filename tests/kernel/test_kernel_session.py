"""The kernel runs the REPL's session and meta-command table (grl/interactive): a
mistaken command is an error reply, the loop's failures between cells are told, and the
commands of either front end work in the other."""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest

from .conftest import TIMEOUT, run, text

pytestmark = pytest.mark.slow  # a kernel process


@pytest.fixture(scope="module")
def kc(grl_kernel):
    return grl_kernel[1]


def test_an_unknown_command_is_an_error_reply_with_a_suggestion(kc):
    reply, out = run(kc, ",pause\n,stpe 2")
    assert reply["status"] == "error"
    assert (
        reply["evalue"] == "unknown command ,stpe: did you mean ,stop or ,step? (,help lists them)"
    )
    assert "Traceback" not in text(out)


def test_a_cycle_that_fails_between_cells_is_told_and_pauses_the_loop(kc):
    reply, out = run(
        kc, ",pause\n(define-input n 0)\n(define-signal q (vector-ref (vector 1 2) n))"
    )
    assert reply["status"] == "ok", text(out)
    reply, out = run(kc, "(define-signal q (vector-ref (vector 1 2) (+ n 5)))\n,run")
    assert reply["status"] == "ok", text(out)
    told = list(out)  # the loop may fail while the cell still runs, or after it
    deadline = time.monotonic() + TIMEOUT
    while time.monotonic() < deadline and "control loop is paused" not in text(told):
        try:
            msg = kc.get_iopub_msg(timeout=1)
        except Exception:  # queue.Empty: nothing yet
            continue
        if msg["msg_type"] == "stream":
            told.append(msg)
    said = text(told)
    assert "vector-ref" in said and "control loop is paused (,resume continues)" in said
    assert any(m["content"]["name"] == "stderr" for m in told)
    reply, out = run(kc, ",stats")
    assert "(paused)" in text(out)


def test_the_repls_commands_work_in_a_cell(kc):
    reply, out = run(
        kc, ",pause\n(define-signal q 0)\n(define-signal z (* 2 cycle))\n,step 3\n,signals z"
    )
    assert reply["status"] == "ok", text(out)
    assert "cycle " in text(out) and "z" in text(out)
    reply, out = run(kc, ",stats")
    assert "last relink:" in text(out)


WANDER = str(Path(__file__).resolve().parents[2] / "examples" / "wander.grl")


def test_the_debugger_in_a_cell(kc):
    reply, out = run(
        kc, f",pause\n,reset\n,load {WANDER}\n,sim cluttered\n,break blocked?\n,step 500"
    )
    assert reply["status"] == "ok", text(out)
    m = re.search(r"break 1: blocked\? at cycle (\d+)", text(out))
    assert m, text(out)
    cycle = int(m.group(1))
    reply, out = run(kc, f",at {cycle} blocked?\n,why base {cycle}")
    assert reply["status"] == "ok", text(out)
    assert f"blocked? at cycle {cycle} = #t" in text(out)
    assert "won: the first active of (escape avoid wander)" in text(out)
    reply, out = run(kc, "(define-signal avoid (behavior blocked? (rt-vector away 0.0)))\n,whatif")
    assert reply["status"] == "ok", text(out)
    assert f"the outputs first differ at cycle {cycle}" in text(out)
    pictures = [m for m in out if m["msg_type"] == "display_data"]
    assert pictures and "image/png" in pictures[0]["content"]["data"]
    reply, out = run(kc, ",rewind 3")
    assert f"rewound to cycle {cycle - 2}, paused" in text(out)
    reply, out = run(kc, ",rewind 100000")
    assert reply["status"] == "error" and "cannot rewind 100000 cycles" in reply["evalue"]
