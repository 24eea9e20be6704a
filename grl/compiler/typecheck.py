"""Types and shapes of the linked network's nodes: each node's from its arguments'
(SPEC's operators, grl/compiler/operators.py), a state element's input against its
initial value, and the answers an element's checks and a Deferred's build get
through the `Typing` context (grl/signals/machine.py). The one home of types and
shapes: behaviors ask it too (grl/behaviors/kinds.py)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from grl.errors import GrlError, LinkError
from grl.reader.printer import write_string
from grl.signals.lifting import runtime_value
from grl.signals.machine import SignalType, Typing
from grl.signals.signal import Signal, article

from . import operators
from .network import DELAYED, GroupNode, Node, holds_floats, scalar, value_type

if TYPE_CHECKING:  # the linker builds on this module; this one only names its type
    from .link import Linker


def typecheck(n: Node) -> None:
    """Give `n` its type and shape from its arguments (already typed)."""
    try:
        if n.kind == "const" or n.kind == "input":
            n.vtype, n.shape = value_type(n.value)
        elif n.kind == "clock":
            n.vtype, n.shape = "number", ()
        elif n.kind == "state":
            if n.op in ("rising-edge", "falling-edge", "toggle"):
                n.vtype, n.shape = "bool", n.args[0].shape
            elif n.op == "true-time":
                n.vtype, n.shape = "number", ()
            else:
                n.vtype, n.shape = value_type(n.value)
            if n.op not in DELAYED:
                check_state_input(n)
        else:
            infos = [
                operators.ArgInfo(
                    a.vtype,
                    a.shape,
                    a.label,
                    a.value if a.kind == "const" else None,
                    holds_floats(a),
                )
                for a in n.args
            ]
            n.vtype, n.shape = operators.infer(n.op, infos)
    except GrlError as e:
        raise e.located(n.span) from None


def check_state_input(n: Node) -> None:
    """A state element's input against its initial value (type and shape)."""
    if n.op == "register" or not n.args:
        return
    x = n.args[0]
    if n.op in ("toggle", "true-time"):
        if x.shape:
            raise LinkError(
                f"{n.op}: the input {x.label} is a vector; {n.op} takes "
                "a boolean signal (apply it to each element)",
                n.span,
            )
        return
    if n.op in ("rising-edge", "falling-edge"):
        return
    if x.shape != n.shape:
        raise LinkError(
            f"{n.op}: the input {x.label} has shape "
            f"{shape_text(x.shape)} but the initial value "
            f"{write_string(n.value)} has shape {shape_text(n.shape)}",
            n.span,
        )
    if n.op == "integrator" and x.vtype in ("bool", "symbol"):
        raise LinkError(
            f"integrator: type clash: the input {x.label} is a {x.vtype}, not a number", n.span
        )
    if "any" not in (x.vtype, n.vtype) and x.vtype != n.vtype:
        raise LinkError(
            f"{n.op}: type clash: the input {x.label} is a {x.vtype} but "
            f"the initial value {write_string(n.value)} is a {n.vtype} "
            "(give an initial value of the input's type)",
            n.span,
        )
    if n.op == "latch" and n.args[1].shape and n.args[1].shape != x.shape:
        raise LinkError(
            f"latch: the gate {n.args[1].label} has shape "
            f"{shape_text(n.args[1].shape)} but the value {x.label} has "
            f"shape {shape_text(x.shape)}",
            n.span,
        )


class LinkTyping(Typing):
    """The linker's types, as an element's checks see them (every signal is linked
    and typed), or as a Deferred's build asks (`building`: the signal is resolved and
    typed then and there)."""

    def __init__(self, linker: Linker, building: bool = False) -> None:
        self.linker = linker
        self.building = building

    def type_like(self, register: Signal, init: Signal) -> None:
        memo = self.linker.memo
        self.linker.type_like(scalar(memo[id(register)]), scalar(memo[id(init)]))

    def type_of(self, signal: object) -> SignalType:
        linker = self.linker
        if not self.building:
            return signal_type(linker.memo[id(signal)])
        if not isinstance(signal, Signal):
            try:
                n = linker.constant(runtime_value(signal), None)
            except GrlError:  # not a run-time value: what it is is its user's to say
                return SignalType("any", (), write_string(signal), signal, "a value")
            linker.typecheck(n)
            return signal_type(n)
        resolved = linker.resolve(signal)
        if isinstance(resolved, Node) and not linker.type_now(resolved):
            return SignalType("any", (), resolved.label, resolved.value, "a value")
        return signal_type(resolved)


def signal_type(n: Node | GroupNode) -> SignalType:
    if isinstance(n, GroupNode):
        name = n.gtype.name
        return SignalType("group", (), name, None, article(name), n.gtype)
    return SignalType(n.vtype, n.shape, n.label, n.value, type_text(n), None, n.kind == "const")


def type_text(n: Node) -> str:
    what = {"number": "number", "bool": "boolean", "symbol": "symbol"}.get(n.vtype, "value")
    return f"a vector of {n.shape[0]} {what}s" if n.shape else f"a {what}"


def zero_like(n: Node, current: object) -> object:
    """A value of `n`'s type and shape: `current` if it is one."""
    import numpy as np

    from grl.reader.datum import Symbol

    if value_type(current) == (n.vtype, n.shape) or n.vtype == "any":
        return current
    if n.kind == "const":
        return n.value
    if n.vtype == "symbol":
        return Symbol.intern("unset")  # never seen: the let binds it before any read
    if n.shape:
        return np.zeros(n.shape, dtype=bool if n.vtype == "bool" else float)
    return False if n.vtype == "bool" else 0


def shape_text(shape: tuple) -> str:
    return "scalar" if not shape else f"vector of {shape[0]}"
