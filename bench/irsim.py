"""A third-party simulator driving grl through the public API (issue 28, "A host's
inputs"): IR-SIM (`pip install ir-sim`) steps a differential robot with a 2D lidar in a
walled room; each cycle the host makes 16 sonar-like sectors of the scan (the nearest
return in each), hands them and the robot's pose to a grl wall follower with
`set_input`, runs one `step` and reads the command, which drives IR-SIM's next step.

    python bench/irsim.py [--cycles N] [--rounds R] [--backend c]

Timed per cycle, interleaved in the one process: IR-SIM's own `env.step`, the host's
glue (the sectors from the scan, the pose from the state: not grl's), and grl's part
(`set_input` of the sectors and the three pose numbers, `rt.step()`, reading `base`).
The pose is given as the host has it, numpy float64 scalars read out of IR-SIM's state
array. Cycles take turns (KINDS): grl's part timed whole; timed piece by piece; timed
whole with the pose converted to Python floats first. Medians over each round's cycles
of each kind; a round starts a new world and a new Runtime. Without ir-sim installed it
says so and exits 0.

`--backend c` runs the wall follower on the native step function (`Runtime(backend="c")`,
docs/c-backend.md), as a host that has a C compiler may.

Target (issue 28): grl's part under 2% of IR-SIM's step.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import os
import statistics
import sys
import tempfile
import time

import numpy as np

from grl import Runtime

# this file is irsim.py too: IR-SIM's package must not be found as this script's folder
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [d for d in sys.path if os.path.abspath(d or ".") != _HERE]

SECTORS = 16
BEAMS = 160  # IR-SIM's lidar2d, over the whole circle
WORLD = f"""\
world: {{height: 10, width: 10, step_time: 0.1, sample_time: 0.1, collision_mode: stop}}
robot:
  - kinematics: {{name: diff}}
    shape: {{name: circle, radius: 0.2}}
    state: [2.0, 1.0, 0.0]
    vel_max: [1.0, 1.5]
    sensors:
      - {{name: lidar2d, range_min: 0, range_max: 5, angle_range: {2 * math.pi!r},
          number: {BEAMS}}}
obstacle:
  - {{shape: {{name: rectangle, length: 10, width: 0.2}}, state: [5.0, 0.1, 0.0]}}
  - {{shape: {{name: rectangle, length: 10, width: 0.2}}, state: [5.0, 9.9, 0.0]}}
  - {{shape: {{name: rectangle, length: 0.2, width: 10}}, state: [0.1, 5.0, 0.0]}}
  - {{shape: {{name: rectangle, length: 0.2, width: 10}}, state: [9.9, 5.0, 0.0]}}
  - {{shape: {{name: rectangle, length: 2.0, width: 2.0}}, state: [5.0, 5.0, 0.0]}}
"""

# examples/wall-follow.grl's logic in IR-SIM's units (m, m/s, rad/s), with the pose read:
# slower on the room's east side, heading east
PROGRAM = """\
(define-input sonar (make-vector 16 5.0))   ; m, sector 0 straight ahead, counterclockwise
(define-input pose-x 0.0)
(define-input pose-y 0.0)
(define-input heading 0.0)

(define-signal right (vector-min (vector-region sonar 11 3)))          ; sectors 11-13
(define-signal front (vector-min (vector-region-circular sonar 15 3)))  ; 15, 0, 1
(define-signal distance 0.5)
(define-signal gain 3.0)
(define (steer-toward range) (clamp (* (- gain) (- range distance)) -0.8 0.8))
(define-signal east (and (> pose-x 7.0) (< (abs heading) 0.8) (> pose-y 0.0)))
(define-signal cruise (if east 0.25 0.4))

(define-signal follow (behavior #t (rt-vector (steer-toward right) cruise)))
(define-signal corner (behavior (< front 0.8) (rt-vector 1.2 0.15)))
(define-output base
  (motor-vector (if (activation-level corner) corner follow)))
"""


def sectors_of(angle_min: float, increment: float) -> tuple[np.ndarray, np.ndarray]:
    """The beam order that puts each sector's beams together, and where each sector
    starts in it (for np.minimum.reduceat): sector k is centred on k * 2π/16."""
    angles = angle_min + increment * np.arange(BEAMS)
    width = 2 * math.pi / SECTORS
    sector = np.round(angles / width).astype(int) % SECTORS
    order = np.argsort(sector, kind="stable")
    starts = np.searchsorted(sector[order], np.arange(SECTORS))
    return order, starts


def world(folder: str):
    import irsim

    path = os.path.join(folder, "irsim-world.yaml")
    with open(path, "w") as f:
        f.write(WORLD)
    return irsim.make(path, headless=True, log_level="WARNING")


KINDS = ("grl", "pieces", "grl, Python floats")
"""The three kinds of cycle, in turn: grl's part timed whole, timed piece by piece (the
clocks between the pieces cost a little), and timed whole with the pose as Python
floats."""


def run(folder: str, cycles: int, backend: str = "python") -> dict[str, float]:
    """One round: µs per cycle (medians) of IR-SIM's step, the host's glue, grl's part
    and its pieces; how far the robot drove and how many cycles it collided."""
    env = world(folder)
    robot = env.robot_list[0]
    scan = env.get_lidar_scan()
    order, starts = sectors_of(scan["angle_min"], scan["angle_increment"])
    rt = Runtime(dt=env.step_time, backend=backend)
    rt.eval(PROGRAM, "<irsim wall follower>")
    if backend == "c" and not hasattr(rt.step_function.fn, "native"):
        raise SystemExit("the C back end fell back to Python on the wall follower")
    pieces = ("set_input sonar", "set_input pose", "step", "read base")
    parts: dict[str, list[float]] = {
        k: [] for k in ("IR-SIM step", "host glue", "grl", "grl, Python floats", *pieces)
    }
    clock = time.perf_counter
    command = [0.0, 0.0]
    collided = 0
    travelled = 0.0
    for c in range(cycles):
        kind = KINDS[c % len(KINDS)]
        t0 = clock()
        env.step(command)
        t1 = clock()
        ranges = env.get_lidar_scan()["ranges"]
        sonar = np.minimum.reduceat(ranges[order], starts)
        state = robot.state
        x, y, th = state[0, 0], state[1, 0], state[2, 0]  # numpy float64 scalars
        if kind == "grl, Python floats":
            x, y, th = float(x), float(y), float(th)
        t2 = clock()
        if kind == "pieces":
            rt.set_input("sonar", sonar)
            t3 = clock()
            rt.set_input("pose-x", x)
            rt.set_input("pose-y", y)
            rt.set_input("heading", th)
            t4 = clock()
            rt.step()
            t5 = clock()
            base = rt.value("base")
            command = [base["translation"], base["rotation"]]
            t6 = clock()
            for k, dt in zip(pieces, (t3 - t2, t4 - t3, t5 - t4, t6 - t5)):
                parts[k].append(dt)
        else:  # the same calls, timed whole
            rt.set_input("sonar", sonar)
            rt.set_input("pose-x", x)
            rt.set_input("pose-y", y)
            rt.set_input("heading", th)
            rt.step()
            base = rt.value("base")
            command = [base["translation"], base["rotation"]]
            parts[kind].append(clock() - t2)
        parts["IR-SIM step"].append(t1 - t0)
        parts["host glue"].append(t2 - t1)
        collided += bool(robot.collision)
        travelled += abs(command[0]) * env.step_time
    env.end(0)
    out = {k: statistics.median(v) * 1e6 for k, v in parts.items()}
    out["collided"] = collided
    out["travelled"] = travelled
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cycles", type=int, default=3000)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--backend", choices=("python", "c"), default="python")
    args = p.parse_args()
    try:
        with contextlib.redirect_stdout(io.StringIO()):  # its tries of GUI backends
            import irsim
    except ImportError:
        print("ir-sim is not installed (pip install ir-sim): nothing measured")
        return
    print(f"load average {os.getloadavg()[0]:.1f}")
    rounds = []
    with tempfile.TemporaryDirectory() as folder:
        for _ in range(args.rounds):
            rounds.append(run(folder, args.cycles, args.backend))
    print(
        f"IR-SIM {irsim.__version__}, {BEAMS}-beam lidar in {SECTORS} sectors, "
        f"{args.cycles} cycles a round, {args.rounds} rounds, the {args.backend} back end "
        "(medians per cycle, µs)"
    )
    for r in rounds:
        floats = r["grl, Python floats"]
        pieces = ", ".join(
            f"{k} {r[k]:.1f}" for k in ("set_input sonar", "set_input pose", "step", "read base")
        )
        print(
            f"  IR-SIM step {r['IR-SIM step']:6.1f}  host glue {r['host glue']:4.1f}  grl "
            f"{r['grl']:4.1f} = {r['grl'] / r['IR-SIM step'] * 100:.2f}% of IR-SIM's step "
            f"(pose as Python floats {floats:.1f}, {floats / r['IR-SIM step'] * 100:.2f}%; "
            f"pieces: {pieces}); {r['travelled']:.0f} m driven, {r['collided']} cycles "
            "in collision"
        )


if __name__ == "__main__":
    sys.exit(main())
