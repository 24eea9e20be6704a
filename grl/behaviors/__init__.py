"""Behaviors and arbitration (SPEC §8.1), installed into a Runtime's interpreter.

The `behavior` group type itself (constructor and accessors) comes with the signal
forms. This package adds the arbitration operators (arbitration.py, built at link
time out of inlined operators), accumulators (accumulators.py), and what reads best
in GRL itself (motors.grl: composing, suppression, motor-vector helpers).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from grl.scheme import Interpreter
from grl.scheme.primitives import RuntimeValue, wrong_type
from grl.scheme.procedures import apply_procedure, is_procedure
from grl.signals.library import add_library
from grl.signals.signal import Group
from grl.signals.table import SignalTable

from .accumulators import install_accumulators
from .arbitration import Arbitration

_GRL_SOURCE = Path(__file__).with_name("motors.grl")


def install(interp: Interpreter, table: SignalTable) -> None:
    """Add the behavior library to `interp` (after grl.signals.forms.install)."""
    gtype = _procedure(interp, "behavior")(False, 0).gtype
    arb = Arbitration(gtype)
    for name, fn, lo, hi in (
        ("behavior-or", arb.behavior_or, 0, None),
        ("behavior-max", arb.behavior_max, 0, None),
        ("behavior-+", arb.behavior_sum, 0, None),
        ("weighted-sum", arb.weighted_sum, 0, None),
        ("behavior-average", arb.behavior_average, 0, None),
        ("inhibit", arb.inhibit, 2, 2),
    ):
        interp.define(name, _named(fn, name, lo, hi))
    for name, part in (("compose-activation", 0), ("compose-motor-vector", 1)):
        interp.define(name, _named(_composer(interp, gtype, name, part), name, 2, 2))
    install_accumulators(interp, table)
    interp.load(str(_GRL_SOURCE), library=True)


add_library("behaviors", install)  # every Runtime installs it (grl/signals/library.py)


def _composer(interp: Interpreter, gtype, name: str, part: int):
    """`(compose-activation f b)` / `(compose-motor-vector f b)`: `b` with `f` applied
    to one part. In Python rather than motors.grl so that a wrong argument is reported
    at the user's call, not inside the library."""
    make = _procedure(interp, "behavior")
    accessors = (_procedure(interp, "activation-level"), _procedure(interp, "motor-vector"))

    def compose(f: object, b: object) -> object:
        if not is_procedure(f):
            raise wrong_type(name, "a procedure", f, 1)
        if not isinstance(b, RuntimeValue) or (isinstance(b, Group) and b.gtype is not gtype):
            raise wrong_type(name, "a behavior", b, 2)
        parts = [acc(b) for acc in accessors]
        parts[part] = apply_procedure(f, (parts[part],))
        return make(*parts)

    return compose


def _procedure(interp: Interpreter, name: str) -> Callable[..., Any]:
    """The procedure grl/signals/forms.py defined as `name`."""
    fn = interp.lookup(name)
    assert callable(fn), name
    return fn


def _named(method, name: str, lo: int, hi: int | None):
    def fn(*args: object) -> object:
        return method(*args)

    fn.scheme_name = name  # type: ignore[attr-defined]
    fn.arity = (lo, hi)  # type: ignore[attr-defined]
    return fn


__all__ = ["install"]
