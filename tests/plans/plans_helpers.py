"""Helpers of the plan suites: run a program and read its trace column by column.

`T` and `F` keep the expected columns of a trace short and aligned with the comment
tables above each test, which note what the plan executes in each cycle.
"""

from __future__ import annotations

from grl import Runtime

T, F = True, False


def run(
    src: str, names: list[str], cycles: int, dt: float = 0.01, rt: Runtime | None = None
) -> dict[str, list]:
    """Evaluate `src` (one transaction), trace `names` for `cycles` cycles."""
    rt = rt if rt is not None else Runtime(dt=dt)
    rt.eval(src)
    return steps(rt, names, cycles)


def steps(rt: Runtime, names: list[str], cycles: int) -> dict[str, list]:
    """Trace `names` over the next `cycles` cycles of `rt`."""
    t = rt.trace(names)
    rt.step(cycles)
    return {n: t.column(n) for n in names} | {"cycle": [r[0] for r in t.rows]}
