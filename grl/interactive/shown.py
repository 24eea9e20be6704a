"""The REPL's toolbar: the session's state in one line, each watched signal's value
rounded to what its few columns can show.

The full value is one `,signals` or a name at the prompt away; the toolbar's is for
watching a value move: a float keeps four significant digits, but never fewer than its
whole part and one decimal (`0.30000000000000004` is `0.3`, `12345.678` is `12345.7`,
`0.000123456` is `0.0001235`), element by element in a vector or a group, and what is
still longer than `WIDTH` characters is cut with `…`.
"""

from __future__ import annotations

import math
from numbers import Integral, Real
from typing import TYPE_CHECKING

import numpy as np

from grl import GrlError, GroupValue
from grl.reader import write_string

if TYPE_CHECKING:
    from grl.interactive.session import Session

WIDTH = 30  # characters of one watched value


def toolbar_value(value: object, width: int = WIDTH) -> str:
    """`value` written as the toolbar shows it (Scheme's syntax, rounded, cut to width)."""
    text = _written(value)
    return text if len(text) <= width else text[: width - 1] + "…"


def _written(value: object) -> str:
    if isinstance(value, GroupValue):  # a group: (rt-vector 0.3 300.0)
        return "(" + " ".join([value.type_name, *(_written(v) for v in value.values)]) + ")"
    if isinstance(value, np.ndarray) and value.ndim == 1:  # a vector
        return "#(" + " ".join(_written(v) for v in value) + ")"
    if isinstance(value, Real) and not isinstance(value, (bool, Integral)):
        return write_string(rounded(float(value)))
    return write_string(value)


def rounded(x: float) -> float:
    """`x` to four significant digits, keeping its whole part and one decimal."""
    if x == 0 or not math.isfinite(x):
        return x
    decimals = max(1, 3 - math.floor(math.log10(abs(x))))
    return round(x, decimals)


def status(s: Session) -> list[str]:
    """The toolbar's parts (the caller holds the runtime's lock): rate, cycle, running
    plans, watched values, the error until it is over."""
    loop = s.loop
    parts = [f"{loop.rate:.0f}/{loop.hz:g} Hz" if loop.running else "paused"]
    parts.append(f"cycle {s.rt.cycle}")
    if s.stopped is not None and not loop.running:
        parts.append(s.stopped.split(" at cycle")[0][:40])
    running = [n for n, _ in s.callees() if s.rt.running(n)]
    parts.append("running: " + (" ".join(running) if running else "-"))
    for name in s.watched:
        try:
            v = toolbar_value(s.rt.value(name))
        except GrlError:
            v = "?"
        parts.append(f"{name}={v}")
    if s.toolbar_error is not None:
        first = s.toolbar_error.format().splitlines()
        parts.append("error: " + (first[0] if first else str(s.toolbar_error))[:60])
    return parts
