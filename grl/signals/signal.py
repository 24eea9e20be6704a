"""Signal objects: what GRL code builds at compile time.

A signal is a node of the network: a constant, an input, a computation over other
signals, a state element, a cell of the signal table, a group of named signals, or
a field of a group. It prints as `#{signal 17 front-range}`. Nothing here computes
over time: the compiler links the network and generates the step function.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any

from grl.scheme.primitives import RuntimeValue
from grl.source import Span

if TYPE_CHECKING:  # machine.py, which defines Typing, builds on this module
    from grl.signals.machine import Typing

_serials = itertools.count(1)


class Signal(RuntimeValue):
    """A node of the signal network. `inputs` are signals (or constants)."""

    __slots__ = ("serial", "name", "inputs", "span")
    kind = "signal"

    def __init__(
        self, inputs: tuple[Any, ...] = (), name: str | None = None, span: Span | None = None
    ) -> None:
        self.serial = next(_serials)
        self.name = name
        self.inputs = tuple(inputs)
        self.span = span

    def label(self) -> str:
        return self.name or f"{self.kind} {self.serial}"

    def scheme_repr(self) -> str:
        return f"#{{signal {self.serial}{' ' + self.name if self.name else ''}}}"

    def __repr__(self) -> str:
        return self.scheme_repr()


class Constant(Signal):
    __slots__ = ("value",)
    kind = "constant"

    def __init__(self, value: object, span: Span | None = None) -> None:
        super().__init__((), None, span)
        self.value = value


class Input(Signal):
    """A sensor: the host supplies its value each cycle; `default` fixes its shape."""

    __slots__ = ("default",)
    kind = "input"
    name: str  # an input always has its name

    def __init__(self, name: str, default: object, span: Span | None = None) -> None:
        super().__init__((), name, span)
        self.default = default


class Clock(Signal):
    """`time`, `dt` or `cycle`, read from the runtime's clock each cycle."""

    __slots__ = ()
    kind = "clock"
    name: str  # time, dt or cycle


class Computed(Signal):
    """`op` applied to the current values of `inputs`.

    `op` is a primitive's Scheme name (`+`, `vector-min`, `if` for a multiplexer),
    or `call` with `fn` the Python callable to call every cycle (`lift`).
    """

    __slots__ = ("op", "fn")
    kind = "computed"

    def __init__(
        self,
        op: str,
        inputs: tuple[Any, ...],
        fn: object = None,
        span: Span | None = None,
        name: str | None = None,
    ) -> None:
        super().__init__(inputs, name, span)
        self.op = op
        self.fn = fn


class StateElement(Signal):
    """A signal with memory. `key` identifies it across redefinitions (SPEC §4).

    kinds: previous, integrator, latch, rising-edge, falling-edge, toggle,
    true-time, register. `init` is the value before anything is committed.
    """

    __slots__ = ("state_kind", "init", "key")
    kind = "state"

    def __init__(
        self,
        state_kind: str,
        inputs: tuple[Any, ...],
        init: object,
        key: tuple[Any, ...],
        span: Span | None = None,
        name: str | None = None,
    ) -> None:
        super().__init__(inputs, name, span)
        self.state_kind = state_kind
        self.init = init
        self.key = key


class Cell(Signal):
    """A global name in the signal table; its definition is looked up when linking."""

    __slots__ = ("definition", "role", "defined_at")
    kind = "cell"
    name: str  # a cell always has its global name

    def __init__(self, name: str, role: str = "signal") -> None:
        super().__init__((), name, None)
        self.definition: object = None  # None: declared but not defined
        self.role = role  # signal, input, output, register, action, plan, accumulator
        self.defined_at: Span | None = None


class GroupType:
    """A type of group: a name and its field names (`define-group-type`)."""

    __slots__ = ("name", "fields")

    def __init__(self, name: str, fields: tuple[str, ...]) -> None:
        self.name = name
        self.fields = fields

    def scheme_repr(self) -> str:
        return f"#<group-type {self.name}>"


def article(word: str) -> str:
    """`word` with "a" or "an": an rt-vector, an xy-vector, a behavior."""
    head = word.split("-")[0]
    spelled = len(head) <= 2 and head[:1] in "fhlmnrsx"  # letters said "ef", "ar", "ex"
    return f"an {word}" if word[:1] in "aeiou" or spelled else f"a {word}"


class Group(Signal):
    """A compile-time bundle of named signals; flattened when linked."""

    __slots__ = ("gtype",)
    kind = "group"

    def __init__(
        self, gtype: GroupType, components: tuple[Any, ...], span: Span | None = None
    ) -> None:
        super().__init__(components, None, span)
        self.gtype = gtype

    def component(self, field: str) -> object:
        return self.inputs[self.gtype.fields.index(field)]


class Field(Signal):
    """A field of a signal that is a group once linked (a cell holding a group)."""

    __slots__ = ("gtype", "field")
    kind = "field"

    def __init__(
        self, of: Signal, gtype: GroupType | None, field: str, span: Span | None = None
    ) -> None:
        super().__init__((of,), None, span)
        self.gtype = gtype
        self.field = field


class Deferred(Signal):
    """A signal whose definition is built when the network is linked.

    `build(typing)` returns the signal (or group) to use; it runs at every link, so
    what it gathers (an accumulator's contributions) may change between transactions.
    `typing` is the linker's `Typing` (grl/signals/machine.py): what a signal it
    builds from is (a group, a vector of 3 numbers, a constant) is the linker's answer.
    """

    __slots__ = ("build", "origin")
    kind = "deferred"

    def __init__(
        self,
        build: Callable[[Typing], object],
        name: str | None = None,
        span: Span | None = None,
        origin: tuple[str, tuple[object, ...]] | None = None,
    ) -> None:
        super().__init__((), name, span)
        self.build = build
        # what it is made of, for a host that explains a value (`,why`): the operator's
        # name and its arguments (an arbitration's behaviors)
        self.origin = origin


class GroupValue:
    """The run-time value of a group, as a host sees it: type name, fields, values.

    Reads like a named tuple: `base["rotation"]`, `base.rotation` (a field's `-` is `_`
    as an attribute: `b.activation_level`), `base[0]`, `tuple(base)` and `len(base)` in
    field order, `base._asdict()` a dict of field name to value."""

    __slots__ = ("type_name", "fields", "values")

    def __init__(self, type_name: str, fields: tuple[Any, ...], values: tuple[Any, ...]) -> None:
        self.type_name = type_name
        self.fields = fields
        self.values = values

    def __getitem__(self, field: str | int) -> object:
        if isinstance(field, int):
            return self.values[field]
        try:
            return self.values[self.fields.index(field)]
        except ValueError:
            raise KeyError(
                f"{self.type_name} has no field {field!r} (its fields: {', '.join(self.fields)})"
            ) from None

    def __getattr__(self, name: str) -> object:
        fields = object.__getattribute__(self, "fields")
        for f, v in zip(fields, object.__getattribute__(self, "values")):
            if f.replace("-", "_") == name:
                return v
        raise AttributeError(
            f"{self.type_name} has no field {name!r} (its fields: {', '.join(fields)})"
        )

    def __iter__(self) -> Iterator[object]:
        return iter(self.values)

    def __len__(self) -> int:
        return len(self.values)

    def _asdict(self) -> dict[str, object]:
        return dict(zip(self.fields, self.values))

    def keys(self) -> tuple[Any, ...]:
        """The field names, so that `dict(value)` is `value._asdict()`."""
        return self.fields

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, GroupValue)
            and other.type_name == self.type_name
            and all(_same(a, b) for a, b in zip(self.values, other.values))
        )

    def __hash__(self) -> int:
        return hash(self.type_name)

    def scheme_repr(self) -> str:
        from grl.reader.printer import write_string

        return f"({self.type_name} {' '.join(write_string(v) for v in self.values)})"

    def __repr__(self) -> str:
        return self.scheme_repr()


def _same(a: object, b: object) -> bool:
    if isinstance(a, GroupValue) or isinstance(b, GroupValue):
        return a == b
    try:
        import numpy as np

        return bool(np.all(np.asarray(a) == np.asarray(b)))
    except (TypeError, ValueError):
        return a == b
