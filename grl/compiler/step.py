"""The step function (generate.py makes it): the compiled function a cycle calls, with
what runs and explains it: its source, its state slots, where each named signal's
value is in what it returns, the linked network, the assembly a redefinition rebuilds
from, and the map from each line of its functions to the node it computes."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from .assembly import Assembly
from .layout import StateSlot
from .network import Network, Node


class StepFunction:
    """The generated step function with everything needed to run and explain it."""

    def __init__(
        self,
        fn,
        source: str,
        filename: str,
        where: Sequence[tuple[int, list, object]],
        slots: list[StateSlot],
        roots: dict[str, object],
        network: Network,
        assembly: Assembly | None = None,
    ) -> None:
        self.fn = fn
        # the entry of the Runtime's own cycles where a back end has a cheaper one than
        # `fn` (the C back end's, grl/backends/c/native.py: NativeStep.own), else None
        self.own: Callable[..., Any] | None = None
        self.source = source
        self.filename = filename
        self.slots = slots
        self.roots = roots  # cell name → index into the values tuple, or (GroupType, [..])
        self.network = network
        self.assembly = assembly  # what a redefinition rebuilds from (regenerate)
        # the slots whose keys are new to the program, the others the same as the
        # previous step function's (a redefined plan's state: elements.py), or None
        self.renewed: list[int] | None = None
        # made by the incremental path (rebuild.py) from the previous step function; if
        # not, why a redefinition relinked everything (a Fallback's reason, set by the
        # runtime; None for a step function made otherwise: a Runtime's empty program)
        self.incremental = False
        self.why_full_relink: str | None = None
        self._where = where  # each function's first line, the Line of each line, its code
        self._line_nodes: dict[int, Node] | None = None
        self._signal_lines: dict[str, list[int]] | None = None
        self._codes: dict[int, list] | None = None  # id(a function's code) → its Lines
        self._firsts: dict[int, int] | None = None  # id(a function's code) → its first line

    @property
    def line_nodes(self) -> dict[int, Node]:
        """Line number → the node it computes (made when first asked: errors, views)."""
        if self._line_nodes is None:
            out: dict[int, Node] = {}
            for first, lines, _ in self._where:
                for i, line in enumerate(lines):
                    if line is not None and line.node is not None:
                        out[first + i] = line.node
            self._line_nodes = out
        return self._line_nodes

    @property
    def signal_lines(self) -> dict[str, list[int]]:
        """Signal name → the line numbers computing it."""
        if self._signal_lines is None:
            out: dict[str, list[int]] = {}
            for first, lines, _ in self._where:
                for i, line in enumerate(lines):
                    if line is not None and line.label is not None:
                        _belongs(line.label, first + i, out)
            self._signal_lines = out
        return self._signal_lines

    def lines_of(self, name: str) -> list[str]:
        """The lines of the source that compute the signal `name`, in order."""
        text = self.source.split("\n")
        return [text[i - 1] for i in self.signal_lines.get(name, ())]

    @property
    def codes(self) -> frozenset:
        """The code objects of the step function and of the functions it calls (its
        chunks and groups): what a line tracer follows (grl/runtime/overrun.py)."""
        return frozenset(c for _, _, c in self._where)

    def source_line(self, code: object, lineno: int) -> int:
        """The line of `source` that holds line `lineno` of `code`, one of `codes` (each
        function is compiled on its own, so its lines count from its own first)."""
        if self._firsts is None:
            self._firsts = {id(c): first for first, _, c in self._where}
        return self._firsts[id(code)] + lineno - getattr(code, "co_firstlineno", 1)

    def node_in(self, code: object, lineno: int) -> Node | None:
        """The node computed at line `lineno` of `code`, one of this step function's
        functions (a frame of a failing cycle), or None."""
        if self._codes is None:
            self._codes = {id(c): lines for _, lines, c in self._where}
        lines = self._codes.get(id(code))
        i = lineno - getattr(code, "co_firstlineno", 0)
        if lines is None or not 0 <= i < len(lines) or lines[i] is None:
            return None
        return lines[i].node


def _belongs(label: str, lineno: int, signal_lines: dict[str, list[int]]) -> None:
    """Record line `lineno`, commented `label`, under the signals it computes: the one
    it names ("i", "base.rotation", "i: next state" all belong to their base name) and,
    for a sub-expression labelled "(op ...) in name", that name."""
    label = label.split("  ")[0]  # the comment's label ends where its location starts
    names = {label.split(": next state")[0].split(".")[0]}
    at = label.find(") in ")
    while at >= 0:
        names.add(label[at + len(") in ") :])
        at = label.find(") in ", at + 1)
    for name in names:
        signal_lines.setdefault(name, []).append(lineno)
