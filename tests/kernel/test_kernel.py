"""The GRL kernel through jupyter_client: cells as REPL inputs, errors, rich output,
completion, inspection and interrupts. The tests share one kernel, in order."""

from __future__ import annotations

import base64
import io
import re
import shutil
import time

import pytest

from .conftest import TIMEOUT, result, run, text

PROGRAM = """\
(define-input level 5)
(define-signal y (+ level 37))
(define-signal speed-left (* y 2))
(define-signal speed-right (- y 2))
(define-register phase 0)
(define-plan (mission) (set! phase 1) (wait #f))
"""


@pytest.fixture(scope="module")
def kc(grl_kernel):
    _, kc = grl_kernel
    reply, out = run(kc, PROGRAM)
    assert reply["status"] == "ok", text(out)
    return kc


def test_a_program_runs_and_a_signal_shows_its_value(kc):
    reply, out = run(kc, ",step 2\ny")
    assert reply["status"] == "ok"
    assert re.fullmatch(r"#\{signal \d+ y\} = 42", result(out))
    assert run(kc, "(* 6 7)")[1][-1]["content"]["data"]["text/plain"] == "42"


def test_a_definition_has_no_result_and_a_redefinition_is_reported(kc):
    reply, out = run(kc, "(define-signal extra 1)")
    assert reply["status"] == "ok" and result(out) is None
    _, out = run(kc, "(define-signal extra 2)")
    assert "redefined extra" in text(out)


def test_a_syntax_error_is_an_error_reply_with_its_line_and_column(kc):
    reply, out = run(kc, "(+ 1 2)\n(define-signal w (+ 1 2)")
    assert reply["status"] == "error"
    assert reply["ename"] == "IncompleteInput"  # a GrlSyntaxError: the text ends early
    assert re.match(r"<cell-\d+>:2:1: syntax error: unclosed '\('", reply["traceback"][0])
    assert "(define-signal w (+ 1 2)" in reply["traceback"][1]
    [error] = [m for m in out if m["msg_type"] == "error"]
    assert "Traceback" not in "\n".join(error["content"]["traceback"])


def test_a_failing_cell_changes_nothing(kc):
    run(kc, "(define-signal kept 1)")
    reply, out = run(kc, "(define-signal kept 2)\n(define-signal fresh 3)\n(car 1)")
    assert reply["status"] == "error"
    assert re.match(r"<cell-\d+>:3:1: error: car: expected a pair", text(out))
    _, out = run(kc, ",step\nkept")
    assert result(out).endswith("kept} = 1")
    assert "fresh" not in run(kc, ",signals fresh")[1] and "fresh" not in text(
        run(kc, ",signals fresh")[1]
    )


def test_a_meta_command_line_follows_the_forms_of_its_cell(kc):
    _, out = run(kc, "(define-signal z (+ y 1))\n,step\nz")
    assert result(out).endswith("z} = 43")


def test_completion_offers_the_signals_with_the_prefix(kc):
    reply = kc.complete("(+ 1 speed-", 11, reply=True, timeout=TIMEOUT)["content"]
    assert reply["matches"] == ["speed-left", "speed-right"]
    assert (reply["cursor_start"], reply["cursor_end"]) == (5, 11)
    assert (
        "mission"
        in kc.complete("(start (miss", 12, reply=True, timeout=TIMEOUT)["content"]["matches"]
    )
    reply = kc.complete(",pl", 3, reply=True, timeout=TIMEOUT)["content"]
    assert reply["matches"] == ["plans", "plot"]


def test_inspection_gives_the_definitions_kind_type_and_location(kc):
    reply = kc.inspect("(+ speed-left 1)", 8, reply=True, timeout=TIMEOUT)["content"]
    assert reply["found"]
    info = reply["data"]["text/plain"]
    assert info.startswith("speed-left: signal of type number")
    assert re.search(r"defined at <cell-\d+>:3:1", info)
    assert "(define-signal speed-left (* y 2))" in info
    plan = kc.inspect("mission", 3, reply=True, timeout=TIMEOUT)["content"]
    assert plan["data"]["text/plain"].startswith("mission: plan")
    prim = kc.inspect("(vector-ref v 1)", 3, reply=True, timeout=TIMEOUT)["content"]
    assert "vector-ref: primitive, takes exactly 2 arguments" in prim["data"]["text/plain"]
    assert not kc.inspect("nothing-here", 3, reply=True, timeout=TIMEOUT)["content"]["found"]


def test_trace_with_a_count_shows_a_table(kc):
    reply, out = run(kc, ",pause\n,trace y speed-left 3")
    assert reply["status"] == "ok"
    [table] = [m["content"]["data"] for m in out if m["msg_type"] == "display_data"]
    lines = table["text/plain"].splitlines()
    assert lines[0].split() == ["cycle", "time", "y", "speed-left"]
    assert len(lines) == 4 and all(line.split()[2:] == ["42", "84"] for line in lines[1:])
    assert table["text/html"].startswith("<table>") and table["text/html"].count("<tr>") == 4


def test_show_dot_draws_the_network(kc):
    reply, out = run(kc, ",show speed-left --dot")
    assert reply["status"] == "ok"
    [shown] = [m["content"]["data"] for m in out if m["msg_type"] == "display_data"]
    assert shown["text/plain"].startswith("digraph grl {")
    if shutil.which("dot"):
        svg = shown["image/svg+xml"]
        assert "<svg" in svg and "speed&#45;left" in svg  # Graphviz escapes the dash
    else:  # without Graphviz the DOT text is shown, and the cell says why
        assert "image/svg+xml" not in shown
        assert "Graphviz is not installed" in text(out)


def test_a_redefinition_while_the_loop_drives_the_robot_and_a_plot(kc):
    reply, out = run(
        kc,
        ",sim arena\n(define-output base (rt-vector 0.0 100.0))\n"
        "(start (mission))\n,trace phase\n,run",
    )
    assert reply["status"] == "ok", text(out)
    assert "driven by base" in text(out)
    assert _until(kc, ",plans", "mission: waiting")
    _, out = run(kc, "(define-plan (mission) (set! phase 2) (sleep 100000))")
    assert "redefined mission; mission restarted" in text(out)
    assert _until(kc, ",plans", "mission: sleeping")
    assert _until(kc, "phase", "= 2")
    reply, out = run(kc, ",plot")
    assert reply["status"] == "ok"
    [png] = [m["content"]["data"] for m in out if m["msg_type"] == "display_data"]
    assert "arena" in png["text/plain"] and "phase" in png["text/plain"]
    import matplotlib.image

    picture = matplotlib.image.imread(io.BytesIO(base64.b64decode(png["image/png"])), format="png")
    assert picture.shape[0] > 100 and picture.shape[1] > 100
    run(kc, ",untrace")


def _until(kc, code: str, wanted: str) -> bool:
    """Whether `code`'s output shows `wanted` before the deadline (the loop runs on)."""
    deadline = time.monotonic() + TIMEOUT
    while time.monotonic() < deadline:
        if wanted in text(run(kc, code)[1]):
            return True
        time.sleep(0.05)
    return False


def test_an_interrupt_stops_a_long_evaluation_and_the_kernel_and_loop_go_on(grl_kernel, kc):
    km, _ = grl_kernel
    run(kc, ",run")
    before = _cycle(kc)
    msg_id = kc.execute("(define-signal never 1)\n(let loop () (loop))", stop_on_error=False)
    _busy(kc, msg_id)
    time.sleep(0.3)  # into the loop; an interrupt before it would end the cell as well
    km.interrupt_kernel()
    reply = kc.get_shell_msg(timeout=TIMEOUT)
    assert reply["parent_header"]["msg_id"] == msg_id
    assert reply["content"]["status"] == "error"
    assert "interrupted" in reply["content"]["evalue"]
    after, out = run(kc, "(+ 1 2)")
    assert after["status"] == "ok", after
    assert result(out) == "3", out
    assert "never" not in text(run(kc, ",signals never")[1])  # rolled back
    deadline = time.monotonic() + TIMEOUT
    while _cycle(kc) <= before and time.monotonic() < deadline:
        time.sleep(0.05)
    assert _cycle(kc) > before  # the control loop still runs


def _cycle(kc) -> int:
    return int(re.search(r"cycles: (\d+)", text(run(kc, ",stats")[1])).group(1))


def _busy(kc, msg_id: str) -> None:
    deadline = time.monotonic() + TIMEOUT
    while time.monotonic() < deadline:
        msg = kc.get_iopub_msg(timeout=TIMEOUT)
        if msg["parent_header"].get("msg_id") == msg_id and msg["msg_type"] == "execute_input":
            return
    raise AssertionError("the cell never started")
