"""The dynamic state of Scheme evaluation: the exception-handler stack.

Kept per thread, because a host may run `(scheme ...)` code from its control loop
while a REPL evaluates in another thread.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

from grl.errors import SchemeError
from grl.scheme.conditions import error_object, raised_value

Clause = tuple[Callable[[list[Any], object], object], object]
"""A guard clause that matched a raise: what it runs, `run(env, v)`, and its test's value
`v` (the raised object is in the guard's variable already)."""


class GuardFrame:
    """A `guard` on the handler stack.

    A raise under it tests the guard's clauses right where the raise happens:
    when one matches, `GuardEscape` unwinds to the guard, which runs that clause;
    when none does, the raise goes on to the handlers outside the guard, still in
    place, so a `raise-continuable` can return a value through an unmatched guard.
    """

    __slots__ = ("select",)

    def __init__(self, select: Callable[[object], Clause | None]) -> None:
        self.select = select  # select(obj) -> the matching clause, or None


class GuardEscape(BaseException):
    """Unwinds from a raise to the guard whose clause matched."""

    def __init__(self, frame: GuardFrame, clause: Clause, value: object) -> None:
        self.frame = frame
        self.clause = clause
        self.value = value


class _State(threading.local):
    def __init__(self) -> None:
        self.handlers: list[object] = []  # procedures and GuardFrames


_state = _State()


def handlers() -> list[object]:
    """The current thread's handler stack (innermost last)."""
    return _state.handlers


def scheme_raise(obj: object, continuable: bool) -> object:
    """`raise` / `raise-continuable`: call the current handler where the raise is.

    With no handler, or a `guard` innermost, the raise unwinds as a Python
    exception carrying `obj`.
    """
    from grl.scheme.procedures import apply_procedure

    stack = _state.handlers
    if not stack:
        raise signaled(raised_value(obj, continuable))
    handler = stack.pop()
    try:
        if type(handler) is GuardFrame:
            found = handler.select(obj)
            if found is not None:
                raise GuardEscape(handler, found, obj)
            return scheme_raise(obj, continuable)
        result = apply_procedure(handler, (obj,))
        if continuable:
            return result
        # A handler that returns from a non-continuable raise: a secondary
        # exception, raised in the handler's dynamic environment (the outer ones).
        return scheme_raise(
            error_object("exception handler returned from a non-continuable raise", (obj,)), False
        )
    finally:
        stack.append(handler)


def signaled(e: SchemeError) -> SchemeError:
    """Mark `e` as already offered to the handlers on the stack."""
    e.signaled = True  # type: ignore[attr-defined]  # not declared by SchemeError: conditions.py
    return e


def payload(e: SchemeError) -> object:
    """The Scheme object a caught SchemeError carries (what `guard` binds)."""
    return e.payload if e.payload is not None else e
