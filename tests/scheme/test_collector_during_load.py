"""What evaluating a text does to Python's cyclic garbage collector (interpreter.py):
the objects that exist are frozen while the forms are evaluated and given back after,
the garbage the forms make is still collected, and a host's own frozen objects stay
frozen."""

from __future__ import annotations

import gc
import weakref

import pytest

from grl import Runtime
from grl.errors import GrlError


class _Token:
    """A Python object a cycle can hold, whose end a weak reference sees."""


def test_the_collector_gets_every_object_back_after_a_load_or_an_error() -> None:
    rt = Runtime()
    before = gc.get_freeze_count()
    rt.eval("(define-input a 1.0) (define-signal s (+ a 1))")
    assert gc.get_freeze_count() == before
    with pytest.raises(GrlError):
        rt.eval("(define-signal t (+ a 1)) (car 5)")
    assert gc.get_freeze_count() == before
    assert gc.isenabled()


def test_garbage_cycles_made_while_a_form_runs_are_collected() -> None:
    made: list[weakref.ref] = []

    def cycle() -> None:  # a garbage cycle, made during the evaluation
        token = _Token()
        token.me = token  # type: ignore[attr-defined]
        made.append(weakref.ref(token))

    rt = Runtime()
    rt.define("make-cycle", cycle)
    # enough allocations in the loop for the collector to run during the form
    rt.eval("(do ((i 0 (+ i 1))) ((= i 3000)) (make-cycle) (list 1 2 3 4 5 6 7 8))")
    assert len(made) == 3000
    assert sum(r() is None for r in made) > 2000  # collected while the loop ran


def _tracked(x: object) -> bool:
    """Whether the collector walks `x` (gc.get_objects leaves frozen objects out)."""
    return any(o is x for o in gc.get_objects())


def test_a_host_s_frozen_objects_stay_frozen() -> None:
    rt = Runtime()
    host = [_Token()]  # an object of the host's
    assert _tracked(host)
    gc.freeze()  # as a host does after a fork
    try:
        rt.eval("(define-input a 1.0) (define-signal s (* a 2))")
        assert not _tracked(host)
    finally:
        gc.unfreeze()
    assert _tracked(host)
