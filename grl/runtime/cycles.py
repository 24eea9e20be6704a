"""Running cycles: the loop of `Runtime.run` (simulated or real time) and the errors
a failing cycle reports (the node whose line failed, a motor command that is not
finite, an output callback that raised)."""

from __future__ import annotations

import logging
import time as _time
from collections.abc import Callable
from typing import Any

from grl.compiler.network import Node
from grl.compiler.step import StepFunction
from grl.errors import CallbackError, GrlError, MotorFault, RunError

from .values import root_value

log = logging.getLogger("grl")


def run_loop(
    one_cycle: Callable[[float, float], None],
    sim_cycle: Callable[[], None],
    lock: Any,
    cycles: int | None,
    hz: float | None,
    until: Callable[[], bool] | None,
) -> dict[str, Any]:
    """Run cycles until `cycles` have run or `until()` is true: in simulated time
    (`sim_cycle()`), or with `hz` in real time on a deadline scheduler, `one_cycle(t,
    dt)` (each deadline is the previous one plus the period, so lateness does not
    accumulate); each cycle under `lock`. The achieved rate and the lateness
    statistics."""
    done = 0
    lateness: list[float] = []
    start = _time.perf_counter()
    period = 1.0 / hz if hz else 0.0
    deadline = start
    last = start
    while (cycles is None or done < cycles) and not (until and until()):
        if hz:
            now = _time.perf_counter()
            if deadline > now:
                _time.sleep(deadline - now)
            now = _time.perf_counter()
            lateness.append(max(0.0, now - deadline))
            with lock:
                one_cycle(now - start, now - last if done else period)
            last = now
            deadline += period
        else:
            with lock:
                sim_cycle()
        done += 1
    elapsed = _time.perf_counter() - start
    lateness.sort()
    return {
        "cycles": done,
        "seconds": elapsed,
        "rate": done / elapsed if elapsed > 0 else float("inf"),
        "lateness_p99": lateness[int(0.99 * (len(lateness) - 1))] if lateness else 0.0,
        "lateness_max": lateness[-1] if lateness else 0.0,
    }


def log_raised(err: GrlError) -> None:
    """A failed cycle's warning (its first line), for a host that routes the log. It is
    raised as well, and the host reports it: with no handler configured anywhere,
    logging's last resort would print it a second time (grl run, the REPL), so then
    it is not logged."""
    if log.hasHandlers():
        log.warning("%s", err.format().splitlines()[0])


def cycle_error(step: StepFunction, e: Exception, cycle: int) -> GrlError:
    """The error of a cycle whose step function raised `e`: it names the node whose
    line failed, where the traceback says."""
    node = None
    tb = e.__traceback__
    while tb is not None:
        node = step.node_in(tb.tb_frame.f_code, tb.tb_lineno) or node
        tb = tb.tb_next
    failed = getattr(e, "node", None)  # a native step function's failure names its node
    if node is None and isinstance(failed, Node):  # (grl/backends/c/native.py)
        node = failed
    # a Python class name is noise to a GRL user: the message says what went wrong
    detail = e.sentence() if isinstance(e, GrlError) else str(e) or type(e).__name__
    if node is None:
        return RunError(f"cycle {cycle} failed: {detail}")
    return RunError(f"cycle {cycle}: computing {node.label} failed: {detail}", node.span)


def motor_fault(step: StepFunction, name: str, values: Any, cycle: int) -> MotorFault:
    """The fault of a cycle whose motor command `name` is not finite (SPEC §10.1)."""
    from grl.reader.printer import write_string

    return MotorFault(
        f"cycle {cycle}: the motor command {name} is not "
        f"finite: {write_string(root_value(step.roots[name], values))}",
        step.network.spans.get(name),
        output=name,
    )


def callback_error(cycle: int, name: str, cb: object, error: Exception) -> CallbackError:
    """The error of a committed cycle whose on_output callback `cb` raised."""
    return CallbackError(
        f"cycle {cycle}: the on_output callback "
        f"{getattr(cb, '__qualname__', repr(cb))} of {name} raised "
        f"{type(error).__name__}: {error} (the cycle is committed)",
        output=name,
    )
