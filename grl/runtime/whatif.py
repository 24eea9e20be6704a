"""What if the running program had run instead: the history's recorded inputs through
the current program, from the state at a past cycle, compared with what happened.

Open-loop: each cycle gets the inputs that were recorded, whatever the changed program
would have made the robot do (nothing moves: the step functions are called on copies and
no output callback runs). The state at the first cycle is the recorded one, carried over
to the current program by slot key as a redefinition carries it; an input the current
program has and the recorded one had not reads its default.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from grl.errors import GrlError
from grl.reader import write_string
from grl.signals.signal import GroupValue

from .cycles import cycle_error
from .install import carried_state
from .values import root_value

if TYPE_CHECKING:
    from .history import History

SHOWN = 8  # signals named in "which differ first"


@dataclass
class WhatIf:
    """The comparison: the cycles run, the first that differs and how."""

    first: int  # the first cycle run again
    last: int
    outputs: list[str]
    differs_at: int | None = None  # the first cycle whose outputs differ
    largest: dict[str, float] = field(default_factory=dict)  # per output, the largest difference
    cycles_differing: dict[str, int] = field(default_factory=dict)
    signals: list[str] = field(default_factory=list)  # named signals that differ then
    old: dict[str, list[object]] = field(default_factory=dict)  # per output, per cycle
    new: dict[str, list[object]] = field(default_factory=dict)
    times: list[float] = field(default_factory=list)

    def lines(self) -> list[str]:
        head = (
            f"whatif: cycles {self.first} to {self.last} through the current program, "
            "open-loop on the recorded inputs (the changed program does not move the robot)"
        )
        if self.differs_at is None:
            return [head, "no difference: every output is the same in every cycle"]
        out = [head, f"the outputs first differ at cycle {self.differs_at}"]
        for name in self.outputs:
            if self.cycles_differing.get(name):
                out.append(
                    f"  {name}: differs in {self.cycles_differing[name]} of "
                    f"{self.last - self.first + 1} cycles, by at most {self.largest[name]:g}"
                )
        if self.signals:
            out.append("  the signals that differ first: " + " ".join(self.signals))
        return out


def whatif(history: History, seconds: float | None = None) -> WhatIf:
    """Run the last `seconds` of the history (default all of it) again through the
    running program and compare (see the module)."""
    rt = history.rt
    span = history.span()
    if span is None:
        raise GrlError("the history is empty: no cycle to run again")
    first, last = span
    if seconds is not None:
        if not (math.isfinite(seconds) and seconds > 0):
            raise GrlError(f"whatif: seconds must be a finite number above 0, not {seconds}")
        end = history.frame(last).time
        first = next(f.cycle for f in history.frames if f.time >= end - seconds)
    new = rt.step_function
    outputs = [d.name for d in rt.definitions() if d.role == "output"]
    start = history.frame(first)
    state, _ = carried_state(start.step, new, None, list(start.state), {})
    defaults = {n.label: n.value for n in new.network.inputs}
    result = WhatIf(first, last, outputs)
    for c in range(first, last + 1):
        f, old_values = history.values(c)
        recorded = dict(zip((n.label for n in f.step.network.inputs), f.inputs))
        inputs = [recorded.get(n.label, defaults[n.label]) for n in new.network.inputs]
        try:
            new_values, state = new.fn(inputs, state, f.time, f.dt, c)
        except Exception as e:  # the current program fails on what was recorded
            raise GrlError(f"whatif: {cycle_error(new, e, c).sentence()}") from None
        result.times.append(f.time)
        differs = False
        for name in outputs:
            was = root_value(f.step.roots[name], old_values) if name in f.step.roots else None
            now = root_value(new.roots[name], new_values)
            result.old.setdefault(name, []).append(was)
            result.new.setdefault(name, []).append(now)
            d = difference(was, now)
            if d:
                differs = True
                result.cycles_differing[name] = result.cycles_differing.get(name, 0) + 1
                result.largest[name] = max(result.largest.get(name, 0.0), d)
        if differs and result.differs_at is None:
            result.differs_at = c
            result.signals = _differing(f.step, old_values, new, new_values)
    return result


def _differing(old: Any, old_values: Any, new: Any, new_values: Any) -> list[str]:
    out = []
    for name in new.roots:
        if name in old.roots:
            was = root_value(old.roots[name], old_values)
            if difference(was, root_value(new.roots[name], new_values)):
                out.append(name)
    return out[:SHOWN] + (["..."] if len(out) > SHOWN else [])


def difference(a: object, b: object) -> float:
    """How much two values differ: 0.0 the same; numbers by their distance, groups and
    vectors by their largest part's; anything else 1.0 if unequal (inf: NaN or a
    change of type)."""
    if isinstance(a, GroupValue) and isinstance(b, GroupValue):
        if a.fields != b.fields:
            return math.inf
        return max((difference(x, y) for x, y in zip(a.values, b.values)), default=0.0)
    if isinstance(a, np.ndarray) and isinstance(b, np.ndarray):
        if a.shape != b.shape:
            return math.inf
        return max((difference(x, y) for x, y in zip(a.tolist(), b.tolist())), default=0.0)
    if isinstance(a, bool) or isinstance(b, bool):
        return 0.0 if a is b else 1.0
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        if a == b:
            return 0.0
        d = abs(float(a) - float(b))
        return d if math.isfinite(d) else math.inf
    return 0.0 if write_string(a) == write_string(b) else 1.0
