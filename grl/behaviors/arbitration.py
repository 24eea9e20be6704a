"""Arbitration (SPEC §8.1): combining behaviors into one behavior.

Each operator returns a `Deferred` signal: its network is built when the program is
linked, from the behaviors' current definitions, out of `if`, `+`, `*`, `/`, `>` and
`=`, which the code generator inlines, so arbitration makes no Python call per cycle.
Building at link time is what lets the operator see what each argument is (a binary
or a graded behavior, a scalar, vector or group motor vector) and name the behaviors
when their motor vectors do not agree: what each argument is, is the linker's answer
(the build is handed its `Typing`; grl/behaviors/kinds.py words it).

"Active" means an activation that is true or > 0. Where arithmetic needs a number, a
boolean activation counts as 1 (true) or 0 (false).
"""

from __future__ import annotations

from typing import Any

from grl.errors import LinkError
from grl.scheme.primitives import PRIMITIVES, RuntimeValue
from grl.signals.lifting import as_signal
from grl.signals.machine import SignalType, Typing
from grl.signals.signal import Cell, Computed, Deferred, Field, Group, GroupType, Signal

from .kinds import Kind, kind_of


class Arbitration:
    """The operators, for the `behavior` group type of one interpreter."""

    def __init__(self, behavior: GroupType) -> None:
        self.gtype = behavior

    # --- the operators (each returns what `define-signal` may hold) ----------------

    def behavior_or(self, *bs: object) -> object:
        return self._deferred("behavior-or", bs, self._or)

    def behavior_max(self, *bs: object) -> object:
        return self._deferred("behavior-max", bs, self._max)

    def behavior_sum(self, *args: object) -> object:
        return self._deferred("behavior-+", args, self._sum)

    def weighted_sum(self, *bs: object) -> object:
        return self._deferred("weighted-sum", bs, self._weighted)

    def behavior_average(self, *args: object) -> object:
        return self._deferred("behavior-average", args, self._average)

    def inhibit(self, b: object, c: object) -> object:
        def build(typing: Typing) -> object:
            typing = _Asked(typing)
            ((a, m),) = self._parts(typing, "inhibit", (b,))
            off = 0 if kind_of(typing, a).vtype == "number" else False
            return self._behavior(_if(c, off, a), m)

        return Deferred(build, None)

    # --- building ------------------------------------------------------------------

    def _deferred(self, name: str, args: tuple, combine) -> Deferred:
        def build(typing: Typing) -> object:
            typing = _Asked(typing)
            lead, bs = self._leading(typing, name, args)
            skip = len(args) - len(bs)
            parts = self._parts(typing, name, bs, skip)
            self._agree(typing, name, bs, [m for _, m in parts], skip)
            return combine(typing, parts) if lead is _NONE else combine(typing, parts, lead)

        return Deferred(build, None, origin=(name, args))

    def _leading(self, typing: Typing, name: str, args: tuple) -> tuple[object, tuple]:
        # behavior-+ and behavior-average take an optional leading activation: a
        # first argument that is not a behavior
        if name in ("behavior-+", "behavior-average") and args:
            if typing.type_of(args[0]).gtype is not self.gtype:
                return args[0], args[1:]
        return _NONE, args

    def _parts(
        self, typing: Typing, name: str, bs: tuple, skip: int = 0
    ) -> list[tuple[object, object]]:
        out = []
        seen: dict[int, tuple[object, object]] = {}  # a behavior given twice: the same parts
        for i, b in enumerate(bs, skip):
            t = typing.type_of(b)
            if t.gtype is not self.gtype:
                what = t.text if t.gtype is not None else _plain(b)
                raise LinkError(f"{name}: {_name(b, i)} is {what}, not a behavior")
            if id(b) not in seen:
                seen[id(b)] = (self._activation(typing, b), Field(b, self.gtype, "motor-vector"))
            out.append(seen[id(b)])
        return out

    def _activation(self, typing: Typing, b: Signal) -> object:
        """The activation of the behavior `b`; a constant as its value, so that the
        arbitration is simplified where it is known (an activation of #t or 0)."""
        f = Field(b, self.gtype, "activation-level")
        t = typing.type_of(f)
        return t.value if t.constant and not t.shape else f

    def _agree(self, typing: Typing, name: str, bs: tuple, motors: list, skip: int = 0) -> None:
        first: tuple[int, Kind] | None = None
        for i, m in enumerate(motors):
            k = kind_of(typing, m)
            if not k.known() and k.vtype is None:
                continue
            if first is None:
                first = (i, k)
            elif first[1].clashes(k):
                j, fk = first
                raise LinkError(
                    f"{name}: the motor vectors do not agree: "
                    f"{_name(bs[j], j + skip)}'s is {fk.describe()}, "
                    f"{_name(bs[i], i + skip)}'s is {k.describe()}"
                )

    def _behavior(self, a: object, m: object) -> Group:
        return Group(self.gtype, (as_signal(a), as_signal(m)))

    def _or(self, typing: Typing, parts: list) -> Group:
        # priority: the first active argument's motor vector; none active: the last's
        if not parts:
            return self._behavior(False, 0)
        acts = [active(typing, a) for a, _ in parts]
        motor = parts[-1][1]
        activation = acts[-1]
        for act, (_, m) in zip(acts[-2::-1], parts[-2::-1]):
            motor = _if(act, m, motor)
            activation = _if(act, True, activation)
        return self._behavior(activation, motor)

    def _max(self, typing: Typing, parts: list) -> Group:
        # winner take all; strictly greater replaces, so the earliest wins a tie
        if not parts:
            return self._behavior(False, 0)
        best_a, best_m = parts[0]
        best_n = number(typing, best_a)
        for a, m in parts[1:]:
            n = number(typing, a)
            take = _op(">", n, best_n)
            best_n, best_a = _if(take, n, best_n), _if(take, a, best_a)
            best_m = _if(take, m, best_m)
        return self._behavior(best_a, best_m)

    def _weighted(self, typing: Typing, parts: list, nums: list | None = None) -> object:
        # Σ aᵢ·mᵢ; no term left (all weights the constant 0): the zero of the motor type
        if not parts:
            return 0
        terms = []
        for n, (_, m) in zip(nums or [number(typing, a) for a, _ in parts], parts):
            if isinstance(n, RuntimeValue) or n != 0:
                terms.append(m if not isinstance(n, RuntimeValue) and n == 1 else _op("*", n, m))
        if not terms:
            return _op("*", 0, parts[0][1])
        return terms[0] if len(terms) == 1 else _op("+", *terms)

    def _sum(self, typing: Typing, parts: list, lead: object = None) -> Group:
        nums = [number(typing, a) for a, _ in parts]
        motor = self._weighted(typing, parts, nums)
        if lead is None:
            lead = _add(nums)
        return self._behavior(lead, motor)

    def _average(self, typing: Typing, parts: list, lead: object = None) -> Group:
        # Σ aᵢ·mᵢ / Σ aᵢ, the zero vector when Σ aᵢ = 0; activation: the mean aᵢ
        if not parts:
            return self._behavior(False if lead is None else lead, 0)
        nums = [number(typing, a) for a, _ in parts]
        total = _add(nums)
        msum = self._weighted(typing, parts, nums)
        zero = _op("=", total, 0)
        # msum - msum: the zero of msum's type, and +0.0 where 0 * msum could be -0.0
        motor = _if(zero, _op("-", msum, msum), _op("/", msum, _if(zero, 1, total)))
        if lead is None:
            lead = _op("/", total, len(parts))
        return self._behavior(lead, motor)


_NONE = object()


class _Asked(Typing):
    """The linker's answers, asked once per signal while one arbitration is built."""

    def __init__(self, typing: Typing) -> None:
        self.typing = typing
        self.answers: dict[int, SignalType] = {}

    def type_of(self, signal: object) -> SignalType:
        t = self.answers.get(id(signal))
        if t is None:
            t = self.answers[id(signal)] = self.typing.type_of(signal)
        return t


def _op(name: str, *args: object) -> object:
    """A run-time primitive applied: a plain value now, or a signal."""
    return PRIMITIVES[name](*args)


def _if(test: object, then: object, alt: object) -> object:
    if not isinstance(test, RuntimeValue):
        return then if test is not False else alt
    if then is alt or (
        not isinstance(then, RuntimeValue) and type(then) is type(alt) and then == alt
    ):
        return then  # the same either way (a fallback's constant #t activation)
    return Computed("if", (as_signal(test), as_signal(then), as_signal(alt)))


def _add(xs: list) -> object:
    xs = [x for x in xs if isinstance(x, RuntimeValue) or x != 0]
    if not xs:
        return 0
    return xs[0] if len(xs) == 1 else _op("+", *xs)


def number(typing: Typing, a: object) -> object:
    """The activation `a` as a number: a boolean is 1 or 0."""
    if not isinstance(a, RuntimeValue):
        return (1 if a else 0) if type(a) is bool else a
    vtype = kind_of(typing, a).vtype
    if vtype == "number":
        return a
    if vtype == "bool":
        return _if(a, 1, 0)
    return _op("*", 1, _if(a, a, 0))  # either: a boolean is 1 * #t = 1 or 0


def active(typing: Typing, a: object) -> object:
    """Whether the activation `a` is active: true, or a number > 0."""
    if not isinstance(a, RuntimeValue):
        if isinstance(a, bool):
            return a
        number: Any = a  # a constant activation: a number (a numpy one keeps its type)
        return number > 0
    vtype = kind_of(typing, a).vtype
    if vtype == "bool":
        return a
    if vtype == "number":
        return _op(">", a, 0)
    return _op(">", _if(a, a, 0), 0)


def _name(b: object, i: int) -> str:
    if isinstance(b, Cell):
        return b.name
    if isinstance(b, Deferred) and b.name:
        return b.name
    return f"argument {i + 1}"


def _plain(b: object) -> str:
    from grl.reader.printer import write_string

    if isinstance(b, Cell) and b.definition is None:
        return "not defined"
    if isinstance(b, RuntimeValue):
        return "a signal"
    return write_string(b)


__all__ = ["Arbitration", "active", "number"]
