"""What a host embedding grl needs (issue 16): the program's definitions with their
roles, types and shapes, news of a relink, group values that read like named tuples,
and a step of a measured length."""

from __future__ import annotations

import pytest

from grl import GrlError, GroupValue, Runtime


def test_definitions_list_roles_types_and_shapes():
    rt = Runtime()
    rt.load("examples/patrol.grl")
    defs = {d.name: d for d in rt.definitions()}
    assert (defs["pose-x"].role, defs["pose-x"].type, defs["pose-x"].shape) == (
        "input",
        "number",
        (),
    )
    assert (defs["base"].role, defs["base"].type) == ("output", "rt-vector")
    assert (defs["go-to"].role, defs["go-to"].type) == ("action", "behavior")
    assert defs["patrol"].role == "plan"
    assert (defs["visited"].role, defs["waypoints-x"].shape) == ("register", (4,))
    assert str(defs["base"].span).startswith("examples/patrol.grl:")
    inputs = [d.name for d in rt.definitions() if d.role == "input"]
    assert inputs == ["pose-x", "pose-y", "heading"]


def test_on_relink_tells_the_host_of_an_accepted_change_only():
    rt = Runtime()
    rt.eval("(define-input a 0.0)")
    seen: list[list[str]] = []
    rt.on_relink(lambda r: seen.append([d.name for d in r.definitions() if d.role == "input"]))
    rt.eval("(define-input b (make-vector 3 0.0))")
    with pytest.raises(GrlError):
        rt.eval("(define-signal c (+ undefined-thing 1))")
    assert seen == [["a", "b"]]


def test_group_values_read_like_named_tuples():
    rt = Runtime()
    rt.eval("(define-output base (rt-vector 0.5 300.0))\n(define-signal b (behavior #t base))")
    rt.step()
    base = rt.value("base")
    assert isinstance(base, GroupValue)
    assert base.rotation == base["rotation"] == base[0] == 0.5
    assert tuple(base) == (0.5, 300.0) and len(base) == 2
    assert base._asdict() == dict(base) == {"rotation": 0.5, "translation": 300.0}
    b = rt.value("b")
    assert b.activation_level is True and b.motor_vector.translation == 300.0
    with pytest.raises(
        AttributeError,
        match="rt-vector has no field 'speed' "
        r"\(its fields: rotation, translation\)",
    ):
        _ = base.speed
    with pytest.raises(KeyError, match="rt-vector has no field 'speed'"):
        base["speed"]


def test_a_step_of_a_measured_length():
    rt = Runtime(dt=0.1)
    rt.eval("(define-signal n (integrator 1 0.0))")
    trace = rt.trace(["time", "dt", "n"])
    rt.step(2)
    rt.step(2, dt=0.5)
    rt.step(2)
    times = [round(t, 9) for t in trace.column("time")]
    assert times == [0.0, 0.1, 0.2, 0.7, 1.2, 1.3]
    assert trace.column("dt") == [0.1, 0.1, 0.5, 0.5, 0.1, 0.1]
    assert [round(v, 9) for v in trace.column("n")] == [0.0, 0.1, 0.2, 0.7, 1.2, 1.3]
    with pytest.raises(ValueError, match="step: dt must be a finite number above zero"):
        rt.step(dt=0)


def test_reading_an_output_before_the_first_cycle_says_so():
    rt = Runtime()
    rt.eval("(define-output o 1)")
    with pytest.raises(GrlError, match="no cycle has run since o was defined"):
        rt.value("o")


def test_what_a_host_asks_of_a_program_without_reaching_inside():
    rt = Runtime()
    first = rt.generation
    rt.load("examples/patrol.grl")
    assert rt.generation == first + 1
    assert rt.changed[:3] == ["pose-x", "pose-y", "heading"] and "patrol" in rt.changed
    d = rt.definition("go-to")
    assert (d.role, d.type, str(d.span)) == ("action", "behavior", "examples/go-to.grl:11:1")
    assert rt.definition("nothing") is None
    with pytest.raises(GrlError):
        rt.eval("(define-signal broken (+ nope 1))")
    assert rt.generation == first + 1 and "broken" not in rt.changed  # refused: unchanged
    rt.eval("(define-signal visited-twice (* 2 visited))")
    assert rt.changed == ["visited-twice"] and rt.generation == first + 2
    assert rt.is_bound("wrap") and rt.lookup("wrap") is rt.lookup("wrap")
    assert not rt.is_bound("zz")
    assert "wrap" in rt.global_names() and rt.size() > 10
