"""Runtime.on_input: a host function that supplies an input before every cycle."""

from __future__ import annotations

import pytest

from grl import InputError, Runtime


def test_the_source_is_read_before_every_cycle():
    rt = Runtime()
    rt.eval("(define-input x 0.0) (define-signal y (* 2 x))")
    readings = iter([1.0, 2.5, 4.0])
    rt.on_input("x", lambda: next(readings))
    ys = []
    for _ in range(3):
        rt.step()
        ys.append(rt.value("y"))
    assert ys == [2.0, 5.0, 8.0]


def test_a_refused_or_failing_source_runs_no_cycle():
    rt = Runtime()
    rt.eval("(define-input x 0.0) (define-signal n (integrator 1 0.0))")
    values = iter([1.0, "bad"])
    rt.on_input("x", lambda: next(values))
    rt.step()
    with pytest.raises(InputError, match="input x wants a number, got a Python str"):
        rt.step()
    assert rt.cycle == 1 and rt.value("n") == 0.0
    rt.on_input("x", lambda: 1 / 0)
    with pytest.raises(InputError, match="source of input x failed: ZeroDivisionError"):
        rt.step()
    assert rt.cycle == 1


def test_only_inputs_take_sources():
    rt = Runtime()
    rt.eval("(define-signal y 1)")
    with pytest.raises(InputError, match="y is not an input"):
        rt.on_input("y", lambda: 1)
