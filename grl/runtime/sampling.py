"""Reading a whole cycle in one call, for a host that records every cycle (grl.observe).

`Runtime.sampler(names, plans)` returns a function made for the running step function:
it reads the named signals straight from the last cycle's values tuple (one generated
expression, no GroupValue built) and, for each action and plan, its trigger and its
state's description. A plan's description is computed again only when a state slot it
read last time has changed, so a plan that stays in one state costs a comparison.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from operator import itemgetter
from typing import TYPE_CHECKING, Any

import numpy as np

from grl.errors import GrlError

if TYPE_CHECKING:
    from grl.compiler.step import StepFunction

    from .runtime import Runtime


def make_sampler(
    rt: Runtime, names: Iterable[str], plans: Iterable[str], vector: Callable[..., Any] | None
) -> Callable[[], tuple[Any, ...]]:
    """The function `Runtime.sampler` returns (see there)."""
    step = rt._step
    roots = step.roots
    names, plans = list(names), list(plans)

    def expr(r: object) -> str:
        if isinstance(r, tuple):  # a group: (its type, its parts' roots)
            parts = [expr(p) for p in r[1]]
            return f"({', '.join(parts)}{',' if len(parts) == 1 else ''})"
        return f"(v[{r}] if type(v[{r}]) is not A else V(v[{r}]))"  # a vector: V of it

    for n in names:
        if n not in roots:
            raise GrlError(f"no signal named {n} in the running program")
    body = ", ".join(expr(roots[n]) for n in names)
    space = {"A": np.ndarray, "V": vector or np.ndarray.copy}
    values: Callable[[Any], tuple[Any, ...]] = eval(
        f"lambda v: ({body}{',' if len(names) == 1 else ''})", space
    )
    readers = [_Callee(rt, step, n).read for n in plans]

    def read() -> tuple[Any, ...]:
        if rt._values_roots is not roots or rt._step is not step:
            raise GrlError("this sampler was made for another step function: make a new one")
        if not readers:
            return values(rt._values)
        state = rt._state_vec
        return values(rt._values) + tuple([c(state) for c in readers])

    return read


class _Callee:
    """An action's or a plan's (running, state) from the committed state."""

    def __init__(self, rt: Runtime, step: StepFunction, name: str) -> None:
        self.rt = rt
        self.name = name
        self.trigger = _slot(rt, step, name)
        self.is_plan = _is_plan(step, name)
        # the state slots the last description read, and what they held
        self.key_of: Callable[[list[Any]], tuple[Any, ...]] = lambda state: ()
        self.key: tuple[Any, ...] | None = None
        self.text: str | None = None

    def read(self, state: list[Any]) -> tuple[bool, str | None]:
        running = state[self.trigger] is not False
        if not self.is_plan:
            return running, None
        key = self.key_of(state)
        if not _same(key, self.key):
            self.text, slots = self._describe(state)
            self.key_of = _getter(slots)
            self.key = self.key_of(state)
        return running, self.text

    def _describe(self, state: list[Any]) -> tuple[str, tuple[int, ...]]:
        from .elements import slot_of

        step = self.rt._step
        read_slots: list[int] = []

        def read(register: object) -> object:
            j = slot_of(step, register)
            read_slots.append(j)
            return state[j]

        for linked in step.network.machines:
            where = linked.describe(self.name, read)
            if where is not None:
                return where, tuple(read_slots)
        raise GrlError(f"{self.name} is not a plan")


def _getter(slots: tuple[int, ...]) -> Callable[[list[Any]], tuple[Any, ...]]:
    if len(slots) > 1:
        return itemgetter(*slots)
    return lambda state: tuple(state[j] for j in slots)


def _same(a: tuple[Any, ...], b: tuple[Any, ...] | None) -> bool:
    """Whether two keys of state slots hold the same values (a plan's state number and
    trigger; a vector compares as changed, and its description is made again)."""
    try:
        return a == b
    except ValueError:
        return False


def _slot(rt: Runtime, step: StepFunction, name: str) -> int:
    from .elements import callee_registers, slot_of

    trigger, _ = callee_registers(rt.table, name, None)
    return slot_of(step, trigger)


def _is_plan(step: StepFunction, name: str) -> bool:
    return any(
        linked.describe(name, lambda r: False) is not None for linked in step.network.machines
    )
