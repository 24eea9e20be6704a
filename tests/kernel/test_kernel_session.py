"""The kernel runs the REPL's session and meta-command table (grl/interactive): a
mistaken command is an error reply, the loop's failures between cells are told, and the
commands of either front end work in the other."""

from __future__ import annotations

import time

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
