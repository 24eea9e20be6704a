"""Run-time events under the `grl` logger (issue 16), for a host to route."""

from __future__ import annotations

import logging

import pytest

from grl import GrlError, RunError, Runtime

PROGRAM = """
(define-input x 1.0)
(define-action (turn) (terminate-when (> (true-time (running? turn)) 0.25)) (rt-vector 0.5 0.0))
(define-plan (twice) (turn) (turn))
(define-output base (motor-vector (behavior-or turn (behavior #t (rt-vector 0.0 0.0)))))
(define-signal inverse (/ 1 (vector-ref (vector x) 0)))
"""


def test_definitions_rejections_and_host_starts_are_info(caplog):
    caplog.set_level(logging.INFO, logger="grl")
    rt = Runtime(dt=0.1)
    rt.eval(PROGRAM, "<prog>")
    with pytest.raises(GrlError):
        rt.eval("(define-signal y (+ nope 1))", "<bad>")
    rt.start("twice")
    rt.stop("twice")
    messages = [(r.levelname, r.getMessage()) for r in caplog.records if r.name == "grl"]
    assert messages == [
        ("INFO", "defined or redefined: x turn twice base inverse"),
        ("INFO", "rejected: <bad>:1:21: error: unbound variable: nope"),
        ("INFO", "start twice by the host"),
        ("INFO", "stop twice by the host"),
    ]


def test_a_failed_cycle_is_a_warning(caplog):
    caplog.set_level(logging.WARNING, logger="grl")
    rt = Runtime()
    rt.eval("(define-input x 1)\n(define-signal inverse (quotient 1 x))", "<prog>")
    rt.set_input("x", 0)
    with pytest.raises(RunError):
        rt.step()
    (record,) = [r for r in caplog.records if r.name == "grl"]
    assert record.levelname == "WARNING"
    assert record.getMessage().startswith(
        "<prog>:2:1: run-time error: cycle 0: computing inverse failed"
    )


def test_plan_starts_and_stops_are_debug_only_when_asked(caplog):
    caplog.set_level(logging.INFO, logger="grl")
    rt = Runtime(dt=0.1)
    rt.eval(PROGRAM)
    rt.start("twice")
    rt.step(12)
    assert not [r for r in caplog.records if r.levelname == "DEBUG"]
    caplog.set_level(logging.DEBUG, logger="grl")
    rt.start("twice")
    rt.step(12)
    debug = [r.getMessage() for r in caplog.records if r.levelname == "DEBUG"]
    assert [m.split(": ", 1)[1] for m in debug] == [
        "turn starts",
        "turn stops",
        "turn starts",
        "turn stops",
        "twice stops",
    ]
