"""The unit of each line a picture draws (`front (mm)`, `base.rotation (rad/s)`).

Known, in this order (docs/simulator.md, "Units"):

1. what the program declares in `plot-units` (a signal, or one line of it);
2. the simulator's own: its sensor inputs (`sonar` mm, `heading` rad, ...), the fields
   of the motor groups (`rt-vector`: rotation rad/s, translation mm/s; a behavior's
   motor vector the same; `xy-vector`: x, y mm) and the clock (`time` s);
3. inferred: a signal computed from signals of one unit through operators that keep
   it (min, max, vector-min, vector-ref, vector-region, abs, +, -, clamp, the arms of
   an if, ...), so `(vector-min (vector-region sonar 11 3))` is in mm, while a product,
   a quotient, a root or an angle from atan has no inferred unit (declare it).
"""

from __future__ import annotations

import re

from grl import Runtime

INPUTS = {
    "sonar": "mm",
    "odometer": "mm",
    "pose-x": "mm",
    "pose-y": "mm",
    "heading": "rad",
}
"""The simulator's sensor inputs (its contract with a program: the bumper is a boolean)."""

CLOCKS = {"time": "s", "dt": "s"}

FIELDS = {
    "rt-vector": {"rotation": "rad/s", "translation": "mm/s"},
    "xy-vector": {"x": "mm", "y": "mm"},
    "behavior": {"motor-vector.rotation": "rad/s", "motor-vector.translation": "mm/s"},
}

KEEPING = frozenset(
    (
        "min max vector-min vector-max vector-ref vector-region vector-region-circular "
        "abs + - clamp if floor ceiling round truncate vector"
    ).split()
)
"""Operators whose value has the unit of their (agreeing) signal arguments."""

_NODE = re.compile(r'^\s*(n\d+) \[label="(.*)\\n([^"\\]*)", shape=(\w+)\];$')
_EDGE = re.compile(r"^\s*(n\d+) -> (n\d+);$")


class Units:
    """The units of a running program's signals, as a picture labels them."""

    def __init__(self, rt: Runtime, declared: dict[str, str]) -> None:
        self.rt = rt
        self.declared = declared
        self.types = {d.name: d.type for d in rt.definitions()}
        self._inferred: dict[str, str] = {}

    def of(self, line: str) -> str:
        """The unit of one drawn line (`front`, `sonar[3]`, `base.rotation`), "" if
        none is known."""
        line = re.sub(r"\[\d+\]", "", line)
        if line in self.declared:
            return self.declared[line]
        name, _, field = line.partition(".")
        if field:
            return FIELDS.get(self.types.get(name, ""), {}).get(field, "")
        return self.signal(name)

    def signal(self, name: str) -> str:
        if name in self.declared:
            return self.declared[name]
        if name in INPUTS and self.types.get(name) == "number":
            return INPUTS[name]
        if name in CLOCKS and name not in self.types:
            return CLOCKS[name]
        if name not in self._inferred:
            self._inferred[name] = self._infer(name) if name in self.types else ""
        return self._inferred[name]

    def _infer(self, name: str) -> str:
        """From the network `Runtime.dot` draws: each node's name and operator, and
        the edges from what it reads, in the order of its arguments."""
        nodes: dict[str, tuple[str, str, bool]] = {}
        reads: dict[str, list[str]] = {}
        for line in self.rt.dot(name).splitlines():
            if m := _NODE.match(line):
                label, op, shape = m.group(2), m.group(3), m.group(4)
                nodes[m.group(1)] = (label, op, shape == "ellipse" or op == "input")
            elif m := _EDGE.match(line):
                reads.setdefault(m.group(2), []).append(m.group(1))
        target = next((n for n, (label, _, _) in nodes.items() if label == name), None)
        done: dict[str, str | None] = {}

        def unit(n: str) -> str | None:  # None: no unit known
            if n in done:
                return done[n]
            label, op, is_input = nodes[n]
            done[n] = None  # (a loop through state reads as unknown)
            if label != name and label in self.types:  # another named signal
                u = self.signal(label) or None
            elif is_input:
                u = INPUTS.get(label)
            elif op in KEEPING:
                args = reads.get(n, [])
                if op == "if":
                    args = args[1:]  # the test, a boolean, has no bearing on the unit
                units = {unit(a) for a in args}
                u = units.pop() if len(units) == 1 else None
            else:
                u = None
            done[n] = u
            return u

        return (unit(target) or "") if target is not None else ""
