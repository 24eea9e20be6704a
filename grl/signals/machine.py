"""The state-machine element protocol: how an action or a plan meets the compiler and
the runtime without either of them knowing what an action or a plan is
(docs/architecture.md, "The element protocol").

An element (`StateMachine`) is something in the signal table that a trigger register
turns on and off: it answers its name, its role ("action", "plan"), its trigger
register and its argument registers. That is all the runtime needs to start, stop and
ask about it. Elements of one `family` are linked together (a plan's calls are
checked against the other elements, and recursion among plans is a property of all
of them): the family's link function, given its elements in definition order and a
`Linking` context, returns a `Linked`, which answers for each element by name what
its code reads, the checks it makes once every signal is typed (through a `Typing`
context), the code it emits into the step function (through an `Emission` context:
`Code` lines, each paired with what the generator handed it), and a description of
its current state. The compiler keeps the `Linked` in its network; it sees elements,
never plans.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any, NamedTuple

from grl.signals.signal import Group, GroupType, Signal, StateElement
from grl.signals.table import SignalTable
from grl.source import Span

Owner = tuple[str, Span | None]
"""(name, span) of the element (or its form) a signal is read for: unnamed signals
are labelled and located by it."""


class StateMachine:
    """An element: `name`, `span`, `role`, `trigger` and `args` (name → register),
    and `family`, the function that links the elements of its kind together:
    `family(elements, linking) -> Linked`, with the family's elements by the names
    of their cells, in definition order."""

    __slots__ = ()
    role = "machine"
    family: Callable[[dict[str, StateMachine], Linking], Linked]
    # what every element has (declared here, set by each kind of element)
    # an element has its name; None is allowed here because an element may also be a
    # signal (a plan), whose name may be None: each kind declares its own `name: str`
    name: str | None
    span: Span | None
    trigger: StateElement
    args: dict[str, StateElement]

    def registers(self) -> list[StateElement]:
        """The trigger, then the argument registers, in order."""
        return [self.trigger, *self.args.values()]


class MachineGroup(Group):
    """A group that is the behavior of an element (an action's activation and motor
    vector): arbitration sees the group, the runtime the element it carries."""

    __slots__ = ("machine",)

    def __init__(
        self,
        gtype: GroupType,
        components: tuple[Any, ...],
        machine: StateMachine,
        span: Span | None = None,
    ) -> None:
        super().__init__(gtype, components, span)
        self.machine = machine


def machine_of(definition: object) -> StateMachine | None:
    """The element a cell's definition is, or is the behavior of (None: neither)."""
    if isinstance(definition, StateMachine):
        return definition
    if isinstance(definition, MachineGroup):
        return definition.machine
    return None


def machines(table: SignalTable) -> dict[str, StateMachine]:
    """The table's elements by name, in definition order."""
    out: dict[str, StateMachine] = {}
    for name, cell in table.cells.items():
        m = machine_of(cell.definition)
        if m is not None:
            out[name] = m
    return out


class Running(Signal):
    """`(running? name)` of a cell: the trigger of whatever element it holds once the
    network is linked (the cell may be defined after the expression is built)."""

    __slots__ = ()
    kind = "running"

    def __init__(self, cell: Signal) -> None:
        super().__init__((cell,), None, None)


class Linking(NamedTuple):
    """What a family's link function is handed: the table, every element of the
    network by name, and the names the transaction being linked changed."""

    table: SignalTable
    machines: dict[str, StateMachine]
    changed: list[str]


class SignalType(NamedTuple):
    """A linked signal's type as a check sees it: "number", "bool", "symbol" or
    "any" ("group" for a group, with its `gtype`); its shape (() or (n,)); its label;
    its value if it is a constant or a register (the initial value); `text`, e.g. "a
    vector of 3 numbers"; and `constant`, whether it is a constant (known at link
    time: `value`)."""

    vtype: str
    shape: tuple[Any, ...]
    label: str
    value: object
    text: str
    gtype: GroupType | None = None
    constant: bool = False


class Typing:
    """What the linker offers a `Linked` to type its registers and check its writes,
    and a `Deferred`'s build (grl/signals/signal.py) to ask what a signal is: the
    linker is the one home of types and shapes."""

    def type_like(self, register: Signal, init: Signal) -> None:
        """Give `register` (a let variable) the type and shape of `init`."""
        raise NotImplementedError

    def type_of(self, signal: object) -> SignalType:
        """The type of `signal` once linked. Asked by a Deferred's build, the linker
        resolves `signal` then and there (a loop back to what is being built is its
        CycleError), and a plain value is typed as the constant it links to; "any"
        where the type is not known yet (a register, typed once every element is
        linked)."""
        raise NotImplementedError


class Code(NamedTuple):
    """One line of an element's code: its `text`, and `origin`, what the generator
    paired it with when it handed it out (`Emission.local`: the line computing a signal
    only one part reads), handed back unchanged so that a failing cycle's error names
    that signal; None for the element's own lines (located by `Emission.locate`)."""

    text: str
    origin: object = None

    def indented(self, prefix: str) -> Code:
        return Code(prefix + self.text, self.origin)


class Emission:
    """What the generator hands a family to emit an element's code: the Python
    expression of a signal's committed value (`code`), the state slot of a register
    (`slot`), a name bound to a Python object in the step function's namespace
    (`name_of`), and `locate(index, description, span)`: the line at `index` of the
    emitted lines (and those after it, up to the next located index) computes that part
    of the element, what a failing cycle's error names; a description of None ends the
    part.

    `local(part)`: the lines (`Code`, not indented) that compute the signals only
    `part` reads (a part named in `Linked.placed_reads_of`: nothing else in the network
    reads them and SPEC does not need them every cycle), to put first in that part's
    code, each kept with its `origin`; those signals are computed only in the cycles the
    part runs.

    `use(name)`: the code reads `__now` (the cycle's time in ms, `__t * 1000.0`) or
    `__w` (a list of `(slot, value)` writes, applied in order after every element's
    code): the generator defines them where the code runs (`uses`)."""

    def __init__(
        self,
        code: Callable[[object], str],
        slot: Callable[[object], int],
        name_of: Callable[[object], str],
        local: Callable[[object], list[Code]] | None = None,
    ) -> None:
        self.code = code
        self.slot = slot
        self.name_of = name_of
        self.local = local if local is not None else lambda part: []
        self.located: dict[int, tuple[str, Span | None] | None] = {}
        self.uses: set[str] = set()

    def use(self, name: str) -> None:
        if name not in ("__now", "__w"):
            raise ValueError(f"{name} is not a value the generator defines")
        self.uses.add(name)

    def locate(self, index: int, description: str | None, span: Span | None = None) -> None:
        self.located[index] = (description, span) if description is not None else None


class Linked(ABC):
    """A family's elements, linked: what the compiler asks of them, one element at a
    time (`names`, in the order their code runs). A family implements `names`,
    `reads_of`, `registers_of` and `emit_element`, and where it has them
    `placed_reads_of`, `type_registers_of`, `check_of`, `describe` and `redefine`; the
    whole family's `reads`, `placed_reads`, `type_registers` and `check` are those of
    its elements in order."""

    @abstractmethod
    def names(self) -> list[str]:
        """The elements, in the order their code runs."""

    @abstractmethod
    def reads_of(self, name: str) -> list[tuple[object, Owner]]:
        """Every signal the code of element `name` reads or writes, with its owner (the
        linker links each one)."""

    @abstractmethod
    def registers_of(self, name: str) -> list[StateElement]:
        """Every register the code of element `name` owns (trigger, arguments, its
        internal state), in an order a redefinition with the same shape repeats."""

    @abstractmethod
    def emit_element(self, name: str, emission: Emission) -> list[Code]:
        """The lines of element `name` for the step function body (indented four
        spaces), run after every signal is computed, with `__nx` holding the default
        next state (the committed one with the state elements' next values); located
        from 0 (`Emission.locate`)."""

    def placed_reads_of(self, name: str) -> list[tuple[object, object]]:
        """Every signal the code of element `name` reads, with the part of the code that
        reads it (a hashable key, e.g. a plan state, handed back to `Emission.local`),
        or None where it is read every cycle. A register only written is not read."""
        return [(sig, None) for sig, _ in self.reads_of(name)]

    def type_registers_of(self, name: str, typing: Typing) -> None:
        """Type the registers of element `name` that take their type from a signal
        (before ordering)."""
        return None

    def check_of(self, name: str, typing: Typing) -> None:
        """Checks of element `name` that need every signal typed (raise LinkError)."""
        return None

    def describe(self, name: str, read: Callable[[Signal], object]) -> str | None:
        """Where the element `name` is, read from committed state (`read(register)`);
        None if `name` is not one of these elements that has states."""
        return None

    def redefine(self, elements: dict[str, StateMachine], linking: Linking) -> Linked | None:
        """The family with `elements` (by name: each replaces the element of that name
        and kind, whose parameters it has) in place of the old ones and everything
        else as it is, for a redefinition relinked on its own (`linking.machines`
        holds only `elements`); None if the family must be linked anew (a LinkError is
        the one the full link would report)."""
        return None

    @property
    def reads(self) -> list[tuple[object, Owner]]:
        return [r for name in self.names() for r in self.reads_of(name)]

    def placed_reads(self) -> list[tuple[object, object]]:
        return [r for name in self.names() for r in self.placed_reads_of(name)]

    def type_registers(self, typing: Typing) -> None:
        for name in self.names():
            self.type_registers_of(name, typing)

    def check(self, typing: Typing) -> None:
        for name in self.names():
            self.check_of(name, typing)
