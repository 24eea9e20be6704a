"""The picture of a run (issue 16): labelled axes with units, one shared time axis, a
line per vector element and group field, booleans as steps, no empty panel, the
legend beside the map, the robot at its start and end, marks, 150 dpi, and the user's
matplotlib backend left alone."""

from __future__ import annotations

import sys

import matplotlib
import numpy as np
import pytest

from grl import GrlError, Runtime
from grl.sim import Simulation, load_world
from grl.sim.picture import DPI, panels, save

PROGRAM = """
(define-input sonar (make-vector 16 3000.0))
(define-input pose-x 0.0)
(define-input pose-y 0.0)
(define-signal front (vector-min (vector-region-circular sonar 15 3)))
(define-signal blocked? (< front 600))
(define-signal wheels (vector front (* 2 front)))
(define-signal count (+ cycle 1))
(define-signal goal (xy-vector 3000.0 1000.0))
(define-signal avoid (behavior blocked? (rt-vector 1.0 0.0)))
(define-signal cruise (behavior #t (rt-vector 0.0 300.0)))
(define-output base (motor-vector (behavior-or avoid cruise)))
"""


@pytest.fixture(scope="module")
def run():
    rt = Runtime(dt=0.05)
    rt.eval(PROGRAM)
    sim = Simulation(rt, load_world("arena"))
    trace = rt.trace(["front", "blocked?", "wheels", "base", "count"])
    sim.run(200)
    return sim, trace


def lines_of(ax) -> list:
    return [line for line in ax.get_lines() if np.isfinite(line.get_ydata()).any()]


def test_the_map_and_each_trace_are_labelled_and_none_is_empty(run):
    sim, trace = run
    fig = sim.plot(trace, marks=["goal"])
    map_ax, traces = panels(fig)
    assert (map_ax.get_xlabel(), map_ax.get_ylabel()) == ("x (mm)", "y (mm)")
    assert map_ax.get_title().startswith("arena: ") and "collision" in map_ax.get_title()
    # a unit where one is known for the whole panel: front is a sonar reading, in mm;
    # base's lines have units of their own (in its legend), count has none
    assert [ax.get_ylabel() for ax in traces] == [
        "front\n(mm)",
        "blocked?",
        "wheels",
        "base",
        "count",
    ]
    for ax in [map_ax, *traces]:
        assert lines_of(ax), f"an empty panel: {ax.get_ylabel() or 'the map'}"
    assert traces[-1].get_xlabel() == "time (s)"
    shared = traces[0].get_shared_x_axes()
    assert all(shared.joined(traces[0], ax) for ax in traces)


def test_vectors_and_groups_draw_a_labelled_line_per_part(run):
    sim, trace = run
    fig = sim.plot(trace)
    by_name = {ax.get_ylabel(): ax for ax in panels(fig)[1]}
    assert [line.get_label() for line in by_name["wheels"].get_lines()] == [
        "wheels[0]",
        "wheels[1]",
    ]
    assert [line.get_label() for line in by_name["base"].get_lines()] == [
        "base.rotation (rad/s)",
        "base.translation (mm/s)",
    ]
    wheels = by_name["wheels"].get_lines()
    assert np.allclose(wheels[1].get_ydata(), 2 * np.asarray(wheels[0].get_ydata()))


def test_booleans_are_steps_and_integers_get_whole_ticks(run):
    sim, trace = run
    fig = sim.plot(trace)
    by_name = {ax.get_ylabel(): ax for ax in panels(fig)[1]}
    blocked = by_name["blocked?"]
    assert [t.get_text() for t in blocked.get_yticklabels()] == ["#f", "#t"]
    assert blocked.get_lines()[0].get_drawstyle() == "steps-post"
    ticks = by_name["count"].get_yticks()
    assert all(float(t).is_integer() for t in ticks)


def test_the_legend_is_beside_the_map_and_names_who_drove(run):
    sim, trace = run
    fig = sim.plot(trace, marks=["goal"])
    map_ax, traces = panels(fig)
    # the legend column: the map's legend first, then one per trace of several lines
    legends = [ax.get_legend() for ax in fig.axes if ax.get_label() == "legend"]
    labels = [t.get_text() for t in legends[0].get_texts()]
    assert {"cruise", "avoid", "start", "end", "goal"} <= set(labels)
    assert len(legends) == 3  # the map's, wheels', base's
    assert not map_ax.get_legend()  # nothing drawn over the walls
    assert not any(ax.get_legend() for ax in traces)  # nor over the lines
    assert sim.driving["cruise"] + sim.driving.get("avoid", 0) == sim.cycles


def test_marks_and_the_robot_at_start_and_end(run):
    sim, trace = run
    fig = sim.plot(trace, marks=["goal"])
    map_ax = panels(fig)[0]
    (goal,) = [line for line in map_ax.get_lines() if line.get_label() == "goal"]
    assert list(goal.get_xdata()) == [3000.0] and list(goal.get_ydata()) == [1000.0]
    circles = [p for p in map_ax.patches if p.get_radius() == sim.robot.radius]
    assert [c.center for c in circles] == [sim.start_pose[:2], (sim.robot.x, sim.robot.y)]
    with pytest.raises(GrlError, match="mark front: name an xy-vector signal, or two"):
        sim.plot(trace, marks=["front"])


def test_saved_at_150_dpi_without_touching_the_backend(run, tmp_path):
    sim, trace = run
    before = matplotlib.get_backend()
    fig = sim.plot(trace)
    save(fig, str(tmp_path / "p.png"))
    assert DPI == 150
    from PIL import Image

    with Image.open(tmp_path / "p.png") as image:
        assert image.size == (round(fig.get_figwidth() * 150), round(fig.get_figheight() * 150))
    assert matplotlib.get_backend() == before
    assert "matplotlib.pyplot" not in sys.modules or before == matplotlib.get_backend()
