"""Accumulators (SPEC §8.1): a signal whose inputs are contributed from anywhere.

    (define-accumulator drive behavior-or)
    (contribute! drive avoid 10)           ; any file, any transaction
    (contribute! drive wander 1)

The accumulator is a cell whose definition is an `Accumulation`: the combiner and the
contributions so far, an immutable tuple. `contribute!` gives the cell a new
definition with one more contribution, so a contribution is a signal-table change
like any other: a transaction that does not link takes it back, and an accepted one
takes effect at the next cycle. At every link the contributions are ordered by
priority (highest first; equal priorities in the order they were made) and the
combiner is applied to them.

Contributing a named behavior (a cell) again to the same accumulator replaces its
earlier contribution (reloading a file does not add it twice); an unnamed behavior
is a new contribution each time.
"""

from __future__ import annotations

import numbers
from collections.abc import Callable

from grl.errors import GrlError, LinkError
from grl.reader.datum import Pair
from grl.scheme import Interpreter
from grl.scheme.compiler import Compiler, FormRegistry, Node, bad_syntax, items
from grl.scheme.primitives import fail
from grl.scheme.procedures import apply_procedure, is_procedure, resolve
from grl.scheme.scope import Scope, identifier_symbol, is_identifier
from grl.signals.machine import Typing
from grl.signals.signal import Cell, Deferred
from grl.signals.table import SignalTable
from grl.source import Span


class Contribution:
    __slots__ = ("key", "behavior", "priority", "serial")

    def __init__(self, key: object, behavior: object, priority: numbers.Real, serial: int) -> None:
        self.key = key
        self.behavior = behavior
        self.priority = priority
        self.serial = serial


class Accumulation(Deferred):
    """An accumulator's definition: `combiner` applied, at link time, to the
    contributions in priority order."""

    __slots__ = ("combiner", "contributions")
    name: str  # an accumulator always has its name

    def __init__(
        self, name: str, combiner: object, contributions: tuple, span: Span | None
    ) -> None:
        super().__init__(self._combine, name, span)
        self.combiner = combiner
        self.contributions = contributions

    def _combine(self, typing: Typing) -> object:  # the contributions build their own
        ordered = sorted(self.contributions, key=lambda c: (-c.priority, c.serial))
        try:
            return resolve(apply_procedure(self.combiner, tuple(c.behavior for c in ordered)))
        except GrlError as e:
            raise LinkError(f"accumulator {self.name}: {e.sentence()}") from None

    def with_contribution(
        self, key: object, behavior: object, priority: numbers.Real, serial: int
    ) -> Accumulation:
        kept = [c for c in self.contributions if key is None or c.key != key]
        old = [c for c in self.contributions if key is not None and c.key == key]
        new = Contribution(key, behavior, priority, old[0].serial if old else serial)
        return Accumulation(self.name, self.combiner, tuple(kept) + (new,), self.span)

    def with_combiner(self, combiner: object, span: Span | None) -> Accumulation:
        return Accumulation(self.name, combiner, self.contributions, span)


FORMS = FormRegistry()
"""define-accumulator and contribute!; their context is an `_Accumulators`."""


class _Accumulators:
    """What the accumulator forms work on: the interpreter (an accumulator's name is
    bound to its cell), the signal table, and the serial numbers of contributions (an
    equal priority keeps the order they were made in)."""

    __slots__ = ("interp", "table", "serials")

    def __init__(self, interp: Interpreter, table: SignalTable) -> None:
        self.interp = interp
        self.table = table
        self.serials = iter(range(1, 1 << 62))


def install_accumulators(interp: Interpreter, table: SignalTable) -> None:
    """Add define-accumulator and contribute! to `interp`."""
    FORMS.install(interp, _Accumulators(interp, table))


@FORMS.special("define-accumulator", "(define-accumulator name combiner)")
def _define_accumulator(
    ctx: _Accumulators, c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None
) -> Node:
    shape = "(define-accumulator name combiner)"
    parts = items(form, shape, span)
    if len(parts) != 3 or not is_identifier(parts[1][0]):
        raise bad_syntax(form, shape, span)
    name = identifier_symbol(parts[1][0]).name
    combiner = c.compile(parts[2][0], scope, False, parts[2][1] or span)

    def node(env: object) -> object:
        f = resolve(combiner(env))
        if not is_procedure(f):
            raise fail(
                f"define-accumulator {name}: the combiner must be a procedure "
                "(behavior-or, behavior-+, ...)",
                f,
            ).located(span)
        old = ctx.table.cells.get(name)
        if old is not None and isinstance(old.definition, Accumulation):
            # a redefinition keeps the contributions made from anywhere else
            definition = old.definition.with_combiner(f, span)
        else:
            definition = Accumulation(name, f, (), span)
        cell = ctx.table.define(name, definition, "accumulator", span)
        ctx.interp.define(name, cell)
        return cell

    return node


@FORMS.special("contribute!", "(contribute! accumulator behavior priority)")
def _contribute(
    ctx: _Accumulators, c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None
) -> Node:
    shape = "(contribute! accumulator behavior priority)"
    parts = items(form, shape, span)
    if len(parts) != 4:
        raise bad_syntax(form, shape, span)
    target, behavior, priority = (c.compile(x, scope, False, s or span) for x, s in parts[1:])

    def node(env: object) -> object:
        acc = resolve(target(env))
        b = resolve(behavior(env))
        p = resolve(priority(env))
        if not isinstance(acc, Cell) or not isinstance(acc.definition, Accumulation):
            raise fail("contribute!: expected an accumulator (define-accumulator)", acc).located(
                span
            )
        if not isinstance(p, numbers.Real) or isinstance(p, bool):
            raise fail("contribute!: the priority must be a number", p).located(span)
        key = b.name if isinstance(b, Cell) else None
        if key is None and span is not None:
            # named in messages by where it was contributed
            b = Deferred(_constantly(b), f"the contribution at {span}", span)
        definition = acc.definition.with_contribution(key, b, p, next(ctx.serials))
        ctx.table.define(acc.name, definition, "accumulator", acc.definition.span)
        return acc

    return node


def _constantly(value: object) -> Callable[[Typing], object]:
    """A Deferred's build that is `value` whatever the linker says."""

    def build(typing: Typing) -> object:
        return value

    return build
