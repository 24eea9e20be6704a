"""`grl sim` in the field (issue 23): what a run that was stopped keeps, summaries a
roboticist reads, pictures that show what matters, and sensors with noise."""

from __future__ import annotations

import csv
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent.parent
EXAMPLES = ROOT / "examples"


@pytest.mark.slow
def test_ctrl_c_on_a_long_run_keeps_the_summary_the_picture_and_the_recording(tmp_path):
    picture, rec = tmp_path / "p.png", tmp_path / "rec.csv"
    args = ["sim", "wander", "--world", "cluttered", "--seconds", "100000", "--quiet"]
    args += ["--trace", "front", "--plot", str(picture), "--record", str(rec)]
    proc = subprocess.Popen(
        [sys.executable, "-m", "grl", *args],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, signalled as a terminal's Ctrl-C is
    )
    try:
        end = time.monotonic() + 120
        while not (rec.exists() and rec.stat().st_size > 0):  # cycles are being recorded
            assert proc.poll() is None and time.monotonic() < end, proc.communicate()
            time.sleep(0.05)
        os.killpg(proc.pid, signal.SIGINT)
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 0, err
    assert "Traceback" not in err and "interrupted" not in err
    cycles = int(re.search(r"^simulated (\d+) cycles", out, re.M).group(1))
    assert 0 < cycles < 2_000_000
    assert f"stopped by Ctrl-C (SIGINT) after {cycles} of 2000000 cycles" in out
    assert re.search(r"^collisions: \d+$", out, re.M)
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"picture: {picture}" in out
    with rec.open() as f:
        assert len(list(csv.reader(f))) == cycles + 1  # the header, a row per cycle that ran


@pytest.mark.slow
def test_ctrl_c_on_a_terminal_leaves_the_bar_where_the_run_stopped():
    """In a terminal the progress bar's last frame is the cycle the run stopped at, not a
    full bar: Ctrl-C typed on a pseudo-terminal reaches the foreground group."""
    import pexpect

    args = ["-m", "grl", "sim", "wall-follow", "--world", "corridor", "--seconds", "100000"]
    child = pexpect.spawn(
        sys.executable, args, cwd=str(ROOT), encoding="utf-8", timeout=60, dimensions=(24, 150)
    )
    try:
        child.expect(r"\d+/2000000")  # the bar is drawn
        child.sendintr()
        child.expect(pexpect.EOF)
        out = child.before
    finally:
        child.close(force=True)
    assert child.exitstatus == 0, out
    cycles = int(re.search(r"simulated (\d+) cycles", out).group(1))
    assert f"stopped by Ctrl-C (SIGINT) after {cycles} of 2000000 cycles" in out
    frames = re.findall(r"grl sim +(\d+\.\d)% \[([=> ]+)\] +(\d+)/2000000", out)
    percent, bar, counted = frames[-1]  # the last frame, drawn whole as the bar closes
    assert int(counted) == cycles
    assert bar.count("=") <= float(percent) / 100 * len(bar) + 1, bar


def sim(capsys, *args: str) -> tuple[int, str, str]:
    """`grl sim ARGS` in this process: (status, standard output, standard error)."""
    from grl.cli import main

    status = main(["sim", *args, "--quiet"])
    out, err = capsys.readouterr()
    return status, out, err


STRAIGHT = """
(define-input sonar (make-vector 16 3000.0))
(define-signal right (vector-ref sonar 12))
(define-output base (rt-vector 0.0 300.0))
"""


@pytest.fixture
def straight(tmp_path) -> str:
    """A program that drives straight ahead at 300 mm/s (in the arena: from (2000, 2000)
    toward the wall at x = 4000)."""
    path = tmp_path / "straight.grl"
    path.write_text(STRAIGHT)
    return str(path)


def test_the_summary_gives_the_closest_approach_beside_the_collisions(capsys, straight):
    status, out, err = sim(capsys, straight, "--cycles", "100")
    assert status == 0, err
    lines = out.splitlines()
    # 100 cycles of 0.05 s at 300 mm/s: the centre at x 3500, its rim 300 mm from the wall
    at = lines.index("collisions: 0")
    assert lines[at + 1] == "closest approach: 300 mm at 5.0 s"


def test_a_collision_is_a_closest_approach_of_0_mm(capsys, tmp_path):
    """At 280 mm/s a cycle moves 14 mm: the rim, 1800 mm from the wall, is 8 mm short of
    it after 128 cycles and the 129th move is refused (a collision). That is contact,
    0 mm, not the 8 mm the refused move left."""
    program = tmp_path / "ram.grl"
    program.write_text("(define-output base (rt-vector 0.0 280.0))\n")
    status, out, err = sim(capsys, str(program), "--cycles", "200")
    assert status == 0, err
    lines = out.splitlines()
    at = lines.index("collisions: 1")
    approach = re.fullmatch(r"closest approach: (\d+) mm at ([\d.]+) s", lines[at + 1])
    assert approach, lines[at + 1]
    assert approach.group(1) == "0"
    assert 6.4 <= float(approach.group(2)) <= 6.5  # cycle 129 of 0.05 s (simulated time)


def test_the_closest_approach_is_the_least_over_the_run_not_the_last(capsys, tmp_path):
    program = tmp_path / "there-and-back.grl"
    program.write_text(
        "(define-output base (rt-vector 0.0 (if (< time 5.0) 300.0 -300.0)))\n"
    )  # out to 300 mm from the wall at t = 5 s, then back
    status, out, err = sim(capsys, str(program), "--cycles", "160")
    assert status == 0, err
    assert "closest approach: 300 mm at 5.0 s" in out.splitlines()


def test_a_recording_says_where_it_went_and_how_many_cycles(capsys, tmp_path):
    rec = tmp_path / "run.csv"
    status, out, err = sim(capsys, "obstacle", "--cycles", "120", "--record", str(rec))
    assert status == 0, err
    assert f"recorded 120 cycles to {rec}" in out.splitlines()
    assert len(rec.read_text().splitlines()) == 121


def test_an_mcap_recording_says_where_it_went(capsys, tmp_path):
    pytest.importorskip("mcap")
    rec = tmp_path / "run.mcap"
    status, out, err = sim(capsys, "obstacle", "--cycles", "40", "--record", str(rec))
    assert status == 0, err
    assert f"recorded 40 cycles to {rec}" in out.splitlines()
    from grl.observe import read_recording

    assert len(read_recording(str(rec)).cycles) == 40


@pytest.mark.slow
def test_grl_robot_gives_the_closest_approach_and_its_recording(tmp_path):
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    rec = tmp_path / "robot.mcap"
    r = subprocess.run(
        [sys.executable, "-m", "grl", "robot", "--listen", f"tcp/127.0.0.1:{port}"]
        + ["--seconds", "1", "--record", str(rec), "--noise", "--seed", "3"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    # no commander: the robot stands at the arena's middle, its rim 1800 mm from each wall
    at = lines.index("collisions: 0")
    assert lines[at + 1] == "closest approach: 1800 mm at 0.0 s"  # the truth, noise or not
    assert "noise: sonar 20 mm, odometry 0.02 of each wheel's travel (seed 3)" in lines
    (recorded,) = [line for line in lines if line.startswith("recorded ")]
    assert re.fullmatch(rf"recorded \d+ cycles to {re.escape(str(rec))}", recorded)
    assert rec.stat().st_size > 0


# --- pictures that show what matters without flags ---------------------------------


@pytest.fixture
def drawn(monkeypatch):
    """The Figures `grl sim --plot` saves, as matplotlib drew them (saved as well)."""
    import grl.sim

    figures = []
    save = grl.sim.save_picture

    def keep(fig, path):
        figures.append(fig)
        save(fig, path)

    monkeypatch.setattr(grl.sim, "save_picture", keep)
    return figures


def test_every_trace_axis_has_its_unit(capsys, drawn, tmp_path):
    out = tmp_path / "w.png"
    args = ["wall-follow", "--world", "corridor", "--cycles", "200", "--plot", str(out)]
    status, _, err = sim(capsys, *args, "--trace", "right,front,follow,base")
    assert status == 0, err
    from grl.sim.picture import panels

    _, traces = panels(drawn[0])
    # right and front are sonar readings through vector-min of a region (mm); a group's
    # lines each carry their own
    labels = [ax.get_ylabel() for ax in traces]
    assert labels == ["right\n(mm)", "front\n(mm)", "follow", "base"]
    follow, base = ([line.get_label() for line in ax.get_lines()] for ax in traces[2:])
    assert follow == [
        "follow.activation-level",
        "follow.motor-vector.rotation (rad/s)",
        "follow.motor-vector.translation (mm/s)",
    ]
    assert base == ["base.rotation (rad/s)", "base.translation (mm/s)"]
    assert traces[-1].get_xlabel() == "time (s)"


def test_the_simulators_inputs_and_the_clock_have_their_units(capsys, drawn, tmp_path):
    out = tmp_path / "p.png"
    traced = "heading,pose-x,time,visited"
    status, _, err = sim(capsys, "patrol", "--cycles", "30", "--plot", str(out), "--trace", traced)
    assert status == 0, err
    from grl.sim.picture import panels

    labels = [ax.get_ylabel() for ax in panels(drawn[0])[1]]
    assert labels == ["heading\n(rad)", "pose-x\n(mm)", "time\n(s)", "visited"]


def test_a_program_declares_units_the_picture_cannot_infer(capsys, drawn, tmp_path):
    out = tmp_path / "g.png"
    status, _, err = sim(
        capsys, "graded", "--cycles", "60", "--plot", str(out), "--trace", "bearing,push-back"
    )
    assert status == 0, err
    from grl.sim.picture import panels

    bearing, push = panels(drawn[0])[1]
    assert bearing.get_ylabel() == "bearing\n(rad)"  # (define plot-units '(... (bearing rad)))
    assert push.get_ylabel() == "push-back"


TWO_DRIVERS = """
(define-input sonar (make-vector 16 3000.0))
(define-signal early (behavior (< time 2.0) (rt-vector 0.0 100.0)))
(define-signal late (behavior #t (rt-vector 0.5 0.0)))
(define-signal speed (vector-ref sonar 0))
(define-output base (motor-vector (behavior-or early late)))
"""


def test_the_stretches_each_behavior_drove_are_shaded_on_every_trace(capsys, drawn, tmp_path):
    program = tmp_path / "two.grl"
    program.write_text(TWO_DRIVERS)
    out = tmp_path / "two.png"
    status, _, err = sim(
        capsys, str(program), "--cycles", "80", "--plot", str(out), "--trace", "speed,base"
    )
    assert status == 0, err
    from matplotlib.colors import to_rgb

    from grl.sim.picture import panels

    map_ax, traces = panels(drawn[0])
    path = {line.get_label(): to_rgb(line.get_color()) for line in map_ax.get_lines()}
    for ax in traces:
        shaded = {c.get_label(): c for c in ax.collections}
        # early drove while time < 2.0 (cycles 0-39), late from 2.0 to the end (80 × 0.05 s)
        assert set(shaded) == {"_early drove the base", "_late drove the base"}
        for who, stretch in (("early", (0.0, 2.0)), ("late", (2.0, 4.0))):
            c = shaded[f"_{who} drove the base"]
            spans = [
                (round(p.vertices[:, 0].min(), 6), round(p.vertices[:, 0].max(), 6))
                for p in c.get_paths()
            ]
            assert spans == [stretch]
            assert to_rgb(c.get_facecolor()[0][:3]) == path[who]  # the path's colour


def test_the_laps_are_told_apart_by_the_arrows_colour(capsys, drawn, tmp_path):
    out = tmp_path / "p.png"
    status, _, err = sim(capsys, "patrol", "--seconds", "60", "--plot", str(out))
    assert status == 0, err
    from matplotlib.quiver import Quiver

    from grl.sim.picture import panels

    map_ax = panels(drawn[0])[0]
    (arrows,) = [c for c in map_ax.collections if isinstance(c, Quiver)]
    times = np.asarray(arrows.get_array())
    assert np.all(np.diff(times) >= 0) and times[-1] - times[0] > 30  # coloured by when
    xy = arrows.get_offsets()
    # patrol goes round its square twice: somewhere an arrow of the second lap lies
    # beside one of the first, 10 s later or more
    near = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1)) < 400
    assert (near & (np.abs(times[:, None] - times[None, :]) > 10)).any()
    # each arrow points the way the robot went: from the path point before it
    u, v = arrows.U, arrows.V
    assert np.all(np.hypot(u, v) > 0)
    bars = [child for ax in map_ax.figure.axes for child in ax.child_axes]  # its scale
    assert [bar.get_ylabel() for bar in bars] == ["arrows: time (s)"]


def test_a_programs_declared_marks_are_drawn_without_mark(capsys, drawn, tmp_path):
    out = tmp_path / "p.png"
    status, stdout, err = sim(capsys, "patrol", "--cycles", "20", "--plot", str(out))
    assert status == 0, err
    from grl.sim.picture import panels

    map_ax = panels(drawn[0])[0]
    (waypoints,) = [line for line in map_ax.get_lines() if line.get_label() == "waypoints"]
    points = list(zip(waypoints.get_xdata(), waypoints.get_ydata()))
    assert points == [(1000.0, 1000.0), (3000.0, 1000.0), (3000.0, 3000.0), (1000.0, 3000.0)]
    numbers = [t.get_text() for t in map_ax.texts]
    assert numbers == ["0", "1", "2", "3"]
    status, _, err = sim(capsys, "graded", "--cycles", "5", "--plot", str(tmp_path / "g.png"))
    assert status == 0, err
    (goal,) = [line for line in panels(drawn[1])[0].get_lines() if line.get_label() == "goal"]
    assert list(zip(goal.get_xdata(), goal.get_ydata())) == [(4300.0, 4300.0)]


def test_a_mark_off_the_world_is_still_on_the_picture_and_over_the_path(capsys, drawn, tmp_path):
    """graded's goal (4300, 4300) lies outside the default arena (4 m square): the map
    takes it in, drawn over the path, the arrows and the robot's circles."""
    status, _, err = sim(capsys, "graded", "--cycles", "100", "--plot", str(tmp_path / "g"))
    assert status == 0, err
    from grl.sim.picture import panels

    map_ax = panels(drawn[0])[0]
    (goal,) = [line for line in map_ax.get_lines() if line.get_label() == "goal"]
    (x0, x1), (y0, y1) = map_ax.get_xlim(), map_ax.get_ylim()
    assert x0 < 0 < 4300 < x1 and y0 < 0 < 4300 < y1
    others = [a for a in map_ax.get_children() if a is not goal and a.get_visible()]
    others = [a for a in others if a not in (map_ax.patch, *map_ax.spines.values())]
    assert goal.get_zorder() > max(a.get_zorder() for a in others if a.axes is map_ax)


def test_mark_takes_numbers_for_x_or_y(capsys, drawn, tmp_path):
    """`--mark 5000:-500` is a point, not a signal named 5000; a number beside a vector
    signal is every point's coordinate."""
    args = ["patrol", "--cycles", "5", "--plot", str(tmp_path / "p")]
    status, _, err = sim(capsys, *args, "--mark=5000:-500,waypoints-x:3500")
    assert status == 0, err
    from grl.sim.picture import panels

    lines = {line.get_label(): line for line in panels(drawn[0])[0].get_lines()}
    point = lines["5000:-500"]
    assert list(zip(point.get_xdata(), point.get_ydata())) == [(5000.0, -500.0)]
    row = lines["waypoints-x:3500"]
    assert list(zip(row.get_xdata(), row.get_ydata())) == [
        (1000.0, 3500.0),
        (3000.0, 3500.0),
        (3000.0, 3500.0),
        (1000.0, 3500.0),
    ]
    status, _, err = sim(
        capsys, "patrol", "--cycles", "5", "--plot", str(tmp_path / "q"), "--mark", "nan:1"
    )
    assert status == 1 and "mark nan:1: no signal named nan" in err  # nan is a name


def test_the_marks_pixels_are_in_the_png(capsys, tmp_path):
    """The same run drawn with and without the program's marks: the PNGs are the same
    size and differ where the marks are."""
    from PIL import Image, ImageChops

    source = (EXAMPLES / "patrol.grl").read_text()
    assert "(define plot-marks" in source
    (tmp_path / "go-to.grl").write_text((EXAMPLES / "go-to.grl").read_text())
    unmarked = tmp_path / "unmarked.grl"
    unmarked.write_text(source.replace("(define plot-marks", "(define not-plot-marks"))
    marked = tmp_path / "marked.grl"
    marked.write_text(source)
    for program in (marked, unmarked):
        status, _, err = sim(
            capsys, str(program), "--cycles", "20", "--plot", str(program.with_suffix(""))
        )
        assert status == 0, err
    with Image.open(tmp_path / "marked.png") as a, Image.open(tmp_path / "unmarked.png") as b:
        assert a.size == b.size
        assert ImageChops.difference(a.convert("RGB"), b.convert("RGB")).getbbox() is not None


@pytest.mark.parametrize(
    ("declaration", "message"),
    [
        ("(define plot-marks '((stops xs ys)))", "error: mark stops: no signal named xs"),
        ("(define plot-marks '((stops)))", "plot-marks: each entry is (LABEL X Y) or (LABEL XY)"),
        ("(define plot-marks 7)", "plot-marks must be a list of entries"),
        ("(define plot-units '((speed)))", "plot-units: each entry is (NAME UNIT)"),
    ],
)
def test_a_bad_declaration_is_an_error_before_the_run(capsys, tmp_path, declaration, message):
    program = tmp_path / "bad.grl"
    program.write_text(STRAIGHT + declaration + "\n")
    status, out, err = sim(capsys, str(program), "--cycles", "10", "--plot", str(tmp_path / "b"))
    assert status == 1
    assert message in err and len(err.strip().splitlines()) == 1
    assert "simulated" not in out  # before the run
    assert not (tmp_path / "b.png").exists()


def test_plot_with_no_extension_writes_a_png_and_names_it(capsys, tmp_path):
    status, out, err = sim(capsys, "obstacle", "--cycles", "10", "--plot", str(tmp_path / "out"))
    assert status == 0, err
    assert (tmp_path / "out.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"picture: {tmp_path / 'out.png'}" in out.splitlines()


def test_plot_in_another_format_matplotlib_writes(capsys, tmp_path):
    status, out, err = sim(capsys, "obstacle", "--cycles", "10", "--plot", str(tmp_path / "o.svg"))
    assert status == 0, err
    assert (tmp_path / "o.svg").read_text().lstrip().startswith("<?xml")


def test_a_format_matplotlib_cannot_write_is_an_argument_error_before_the_run(capsys, tmp_path):
    from grl.cli import main

    with pytest.raises(SystemExit) as e:
        main(["sim", "obstacle", "--cycles", "10", "--plot", str(tmp_path / "out.docx")])
    out, err = capsys.readouterr()
    assert e.value.code == 2
    assert "argument --plot: cannot draw" in err and "not docx" in err and "png" in err
    assert out == ""  # nothing ran


def test_a_picture_name_ending_in_a_dot_is_an_argument_error_that_says_so(capsys, tmp_path):
    from grl.cli import main

    with pytest.raises(SystemExit) as e:
        main(["sim", "obstacle", "--cycles", "10", "--plot", str(tmp_path / "out.")])
    out, err = capsys.readouterr()
    assert e.value.code == 2
    assert err.rstrip().endswith("not a name that ends in a dot"), err
    assert out == ""


# --- simulated sensors a controller can be tested against --------------------------


def run_csv(capsys, tmp_path, name: str, *args: str) -> tuple[list[str], str]:
    """`grl sim wander` in the cluttered room, 300 cycles, its front and odometer traced:
    (the summary's lines, the trace's CSV)."""
    out = tmp_path / f"{name}.csv"
    program = tmp_path / "wander-odometer.grl"
    if not program.exists():
        program.write_text(
            (EXAMPLES / "wander.grl").read_text() + "\n(define-input odometer 0.0)\n"
            "(define-input pose-x 0.0)\n(define-signal x pose-x)\n"
        )
    status, stdout, err = sim(
        capsys, str(program), "--world", "cluttered", "--cycles", "300",
        "--trace", "front,odometer,x", "--csv", str(out), *args,
    )  # fmt: skip
    assert status == 0, err
    return stdout.splitlines(), out.read_text()


def test_noise_with_a_seed_is_the_same_run_every_time_and_another_seed_another(capsys, tmp_path):
    plain = run_csv(capsys, tmp_path, "plain")
    noisy = run_csv(capsys, tmp_path, "a", "--noise", "--seed", "5")
    again = run_csv(capsys, tmp_path, "b", "--noise", "--seed", "5")
    other = run_csv(capsys, tmp_path, "c", "--noise", "--seed", "6")
    assert noisy == again  # the same summary, the same trace, cycle for cycle
    assert noisy[1] != other[1] and noisy[1] != plain[1]
    assert "noise: sonar 20 mm, odometry 0.02 of each wheel's travel (seed 5)" in noisy[0]
    assert any(line.startswith("odometry's pose: x ") for line in noisy[0])
    # no noise asked for, or a model of none: the run without noise, exactly
    zero = run_csv(capsys, tmp_path, "d", "--noise", "sonar=0,odometry=0")
    assert zero[1] == plain[1]


def test_the_default_seed_is_0(capsys, tmp_path):
    assert (
        run_csv(capsys, tmp_path, "a", "--noise")[1]
        == run_csv(capsys, tmp_path, "b", "--noise", "--seed", "0")[1]
    )


STANDING = """
(define-input sonar (make-vector 16 3000.0))
(define-input odometer 0.0)
(define-input pose-x 0.0)
(define-input pose-y 0.0)
(define-input heading 0.0)
(define-output base (rt-vector 0.0 0.0))
"""


def readings(
    noise=None, seed: int = 0, cycles: int = 400, program: str = STANDING, world="cluttered"
):
    """What a program's sensor inputs were given each cycle, through the public API."""
    from grl import Runtime
    from grl.sim import Simulation, load_world

    rt = Runtime(dt=0.05)
    rt.eval(program)
    s = Simulation(rt, load_world(world), noise=noise, seed=seed)
    trace = rt.trace(["sonar", "odometer", "pose-x", "pose-y", "heading"])
    s.run(cycles)
    columns = {n: np.array(trace.column(n), dtype=float) for n in trace.names}
    return s, columns


def test_the_sonar_noise_is_gaussian_of_the_given_deviation_around_the_truth():
    from grl.sim import NoiseModel

    _, truth = readings()
    _, noisy = readings(NoiseModel(sonar=40.0))
    error = noisy["sonar"] - truth["sonar"]
    inside = (truth["sonar"] > 200) & (truth["sonar"] < 2800)  # away from the clipping
    assert abs(error[inside].mean()) < 2.0  # 6,400 readings: no bias
    assert 38.0 < error[inside].std() < 42.0
    assert np.isfinite(noisy["sonar"]).all()
    assert (noisy["sonar"] >= 0).all() and (noisy["sonar"] <= 3000).all()
    # sonar noise alone leaves the odometry true
    assert np.array_equal(noisy["pose-x"], truth["pose-x"])


def test_noise_never_makes_a_nan_even_at_its_largest():
    from grl.sim import NoiseModel

    driving = STANDING.replace("(rt-vector 0.0 0.0)", "(rt-vector 0.4 300.0)")
    _, noisy = readings(NoiseModel(sonar=10_000.0, odometry=0.5), program=driving, world="arena")
    for name, values in noisy.items():
        assert np.isfinite(values).all(), name
    assert (noisy["sonar"] >= 0).all() and (noisy["sonar"] <= 3000).all()  # kept in range


def test_odometry_drifts_away_from_the_true_pose_as_the_robot_drives():
    from grl.sim import NoiseModel

    driving = STANDING.replace("(rt-vector 0.0 0.0)", "(rt-vector 0.3 250.0)")  # a circle
    s, truth = readings(program=driving, world="arena", cycles=600)
    s2, noisy = readings(NoiseModel(odometry=0.05), program=driving, world="arena", cycles=600)
    assert s.robot.odometer == s2.robot.odometer  # the robot drove the same: only its odometry
    assert (s.robot.x, s.robot.y) == (s2.robot.x, s2.robot.y)  # ... errs, not its wheels
    drift = np.hypot(noisy["pose-x"] - truth["pose-x"], noisy["pose-y"] - truth["pose-y"])
    assert drift[0] == 0.0  # odometry starts at the true pose
    assert drift[-1] > 50.0 and drift[-100:].mean() > drift[:100].mean()
    assert noisy["odometer"][-1] != truth["odometer"][-1]
    assert abs(noisy["odometer"][-1] - truth["odometer"][-1]) < 0.2 * truth["odometer"][-1]


def test_a_noisy_run_recorded_replays_to_the_same_trace(capsys, tmp_path):
    rec, csv_out = tmp_path / "rec.csv", tmp_path / "trace.csv"
    status, _, err = sim(
        capsys, "obstacle", "--cycles", "150", "--noise", "--seed", "3",
        "--record", str(rec), "--trace", "front,base", "--csv", str(csv_out),
    )  # fmt: skip
    assert status == 0, err
    from grl.cli import main

    assert main(["run", "obstacle", "--inputs", str(rec), "--trace", "front,base"]) == 0
    replayed, _ = capsys.readouterr()
    assert replayed.splitlines() == csv_out.read_text().splitlines()


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("sonar=-1", "sonar=-1: must be from 0 to 10000"),
        ("odometry=nan", "odometry=nan: must be from 0 to 0.5"),
        ("sonar=20,sonar=30", "sonar given twice"),
        ("wheels=3", "wheels=3: give sonar=MM or odometry=FRACTION"),
        ("sonar=lots", "sonar=lots: not a number"),
    ],
)
def test_a_bad_noise_is_a_usage_error(capsys, text, message):
    from grl.cli import main

    with pytest.raises(SystemExit) as e:
        main(["sim", "obstacle", "--noise", text])
    assert e.value.code == 2
    assert f"argument --noise: {message}" in capsys.readouterr().err


class Memory:
    """A Transport (grl.bridge.middleware) that keeps what is published, in memory."""

    def __init__(self) -> None:
        self.sent: dict[str, list[bytes]] = {}

    def publisher(self, topic, msgtype, qos):
        sent = self.sent.setdefault(topic, [])

        class Publisher:
            def put(self, data: bytes) -> None:
                sent.append(bytes(data))

            def undeclare(self) -> None:
                pass

        return Publisher()

    def subscriber(self, topic, msgtype, qos, callback):
        return self.publisher(topic, msgtype, qos)

    def publishers_of(self, topic):
        return []

    def close(self) -> None:
        pass


def served(noise=None, seed: int = 0, cycles: int = 20):
    """The scans' ranges and odometry poses a `grl robot` publishes while it drives."""
    from grl.bridge import messages
    from grl.bridge.robot import RobotServer
    from grl.sim import Noise, load_world

    world = load_world("arena")
    transport = Memory()
    server = RobotServer(world, transport)
    if noise is not None:
        server.noise = Noise(noise, seed)
    for _ in range(cycles):
        server.publish()
        server.robot.drive(world, 0.5, 300.0, 0.05)
    (scan,) = [t for t in transport.sent if t.endswith("scan")]
    (odometry,) = [t for t in transport.sent if t.endswith("odom")]
    scans = [
        np.array(messages.decode(d, "sensor_msgs/msg/LaserScan").ranges)
        for d in transport.sent[scan]
    ]
    odom = [messages.decode(d, "nav_msgs/msg/Odometry").pose.pose for d in transport.sent[odometry]]
    return np.array(scans), np.array([(p.position.x, p.position.y) for p in odom])


def test_grl_robot_serves_noisy_scans_and_odometry_deterministically():
    from grl.sim import NoiseModel

    model = NoiseModel(sonar=20.0, odometry=0.05)
    true_scans, true_poses = served()
    scans, poses = served(model, seed=1)
    again = served(model, seed=1)
    other = served(model, seed=2)
    assert np.array_equal(scans, again[0]) and np.array_equal(poses, again[1])
    assert not np.array_equal(scans, other[0])
    assert not np.isnan(scans).any() and not np.isnan(poses).any()
    seen = np.isfinite(true_scans)
    assert np.array_equal(np.isfinite(scans), seen)  # nothing in range stays so
    error = (scans - true_scans)[seen] * 1000  # mm
    assert 15 < error.std() < 25
    assert np.array_equal(poses[0], true_poses[0])  # odometry starts at the true pose
    assert not np.allclose(poses[-1], true_poses[-1], atol=1e-4)


def test_grl_robot_takes_noise_and_seed():
    from grl.cli import parser
    from grl.sim import NoiseModel

    args = parser().parse_args(["robot", "--noise", "sonar=30", "--seed", "4"])
    assert (args.noise, args.seed) == (NoiseModel(sonar=30.0), 4)
    args = parser().parse_args(["robot", "--noise"])
    assert args.noise == NoiseModel(sonar=20.0, odometry=0.02)
