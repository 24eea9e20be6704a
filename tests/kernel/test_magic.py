"""The %%grl cell magic in an IPython kernel (python3), through jupyter_client."""

from __future__ import annotations

import pytest

from .conftest import TIMEOUT, result, run, start, stop, text


@pytest.fixture(scope="module")
def kc(jupyter_home):
    km, kc = start("python3")
    reply, out = run(kc, "%load_ext grl")
    assert reply["status"] == "ok", text(out)
    yield kc
    stop(km, kc)


def test_a_grl_cell_defines_and_python_reads_back(kc):
    reply, out = run(kc, "%%grl\n(define-input level 5)\n(define-signal y (+ level 37))")
    assert reply["status"] == "ok" and result(out) is None, text(out)
    _, out = run(kc, "rt.set_input('level', 8)\nrt.step()\nrt.value('y')")
    assert result(out) == "45"
    _, out = run(kc, "%%grl\ny")
    assert result(out).endswith(" y} = 45")


def test_another_runtime_by_name(kc):
    run(kc, "%%grl --runtime bot\n(define-signal twice (* 2 21))")
    _, out = run(kc, "bot.step(); bot.value('twice'), 'twice' in rt.names()")
    assert result(out) == "(42, False)"


def test_a_mistake_is_its_located_message_without_a_python_traceback(kc):
    reply, out = run(kc, "%%grl\n(define-signal ok 1)\n(define-signal bad (+ ok)")
    assert reply["status"] == "error"
    shown = text(out)
    assert "<grl-cell-" in shown and ":3:1: syntax error: unclosed" in shown
    assert "Traceback" not in shown and "site-packages" not in shown
    _, out = run(kc, "'ok' in rt.names()")
    assert result(out) == "False"  # the cell was one transaction


def test_a_trace_as_a_data_frame_and_a_simulation_picture_inline(kc):
    reply, out = run(
        kc,
        """\
%%grl --runtime robot
(define-input sonar (make-vector 16 5000.0))
(define-signal ahead (vector-ref sonar 0))
(define-output base (rt-vector 0.3 200.0))""",
    )
    assert reply["status"] == "ok", text(out)
    reply, out = run(
        kc,
        """\
import matplotlib
backend = matplotlib.get_backend()
from grl.sim import Simulation, load_world
sim = Simulation(robot, load_world("arena"))
trace = robot.trace(["ahead"])
for _ in range(40):
    sim.step()
frame = trace.to_frame()
print(type(frame).__name__, len(frame), list(frame.columns))
sim.plot(trace)""",
        timeout=TIMEOUT,
    )
    assert reply["status"] == "ok", text(out)
    assert "DataFrame 40 ['time', 'ahead']" in text(out)
    [picture] = [m["content"]["data"] for m in out if m["msg_type"] == "execute_result"]
    assert picture["image/png"]
    _, out = run(kc, "matplotlib.get_backend() == backend")
    assert result(out) == "True"  # the picture left the notebook's backend alone
