"""Priority arbitration in GRL against the same reactive logic as a py_trees tree.

Run: python bench/arbitration.py [--ticks T]. py_trees is the `bench` extra
(pip install py_trees); without it only the GRL figures are printed.

The logic: N condition -> action pairs, the first pair whose condition holds wins,
and a fallback when none does. In GRL that is N binary behaviors under one
`behavior-or`; in py_trees a `Selector` (memory off, so it re-evaluates from the
first child every tick) of N `Sequence(condition, action)` plus a fallback action,
ticked once per cycle. An action sets the command to i. Each tick the host first
hands both sides the same sensor reading (GRL: `set_input`, py_trees: an attribute).

Workloads (the condition of pair i):
- bands: one range sensor, `range < 10 (i + 1)`; the first band the range is in wins
- vector: a vector of N sensors, `sensors[i] > 0.5`
Scenarios:
- rotating: the winner moves through every position, one step per tick (py_trees
  stops at the winner, so on average it visits half the pairs; GRL computes every
  pair every cycle)
- none: no condition holds; the fallback wins (py_trees visits every pair)

A plain-Python baseline runs the same priority chain as an early-exit loop over the
conditions (what a careful person would write, with no framework): the limit of what a
tick can cost. All three are checked to produce the same command every tick before
timing; each figure is the median of 5 interleaved rounds. Per node is microseconds
per tick divided by N; "marginal" is the cost of one more pair, (t(100) - t(10)) / 90,
which leaves out the fixed cost of a tick. Ratios are GRL / plain and py_trees / GRL.
Target (DESIGN.md): GRL at least 50x faster per node than py_trees.
"""

from __future__ import annotations

import argparse

import numpy as np
from timing import interleaved

from grl import Runtime


def grl_runtime(n: int, workload: str) -> Runtime:
    if workload == "bands":
        lines = ["(define-input range 0.0)"]
        cond = "(< range {limit})"
    else:
        lines = [f"(define-input sensors (make-vector {n} 0.0))"]
        cond = "(> (vector-ref sensors {i}) 0.5)"
    for i in range(n):
        c = cond.format(i=i, limit=10.0 * (i + 1))
        lines.append(f"(define-signal pair{i} (behavior {c} {i}))")
    lines.append("(define-signal fallback (behavior #t -1))")
    pairs = " ".join(f"pair{i}" for i in range(n))
    lines.append(f"(define-output command (motor-vector (behavior-or {pairs} fallback)))")
    rt = Runtime()
    rt.eval("\n".join(lines), "<arbitration bench>")
    return rt


class _World:
    __slots__ = ("reading", "command")

    def __init__(self) -> None:
        self.reading: object = None
        self.command = None


def py_trees_tree(n: int, workload: str, world: _World):
    import py_trees
    from py_trees.common import Status

    class Condition(py_trees.behaviour.Behaviour):
        def __init__(self, i: int) -> None:
            super().__init__(f"condition {i}")
            self.i = i
            self.limit = 10.0 * (i + 1)

        def update(self) -> Status:
            if workload == "bands":
                return Status.SUCCESS if world.reading < self.limit else Status.FAILURE
            return Status.SUCCESS if world.reading[self.i] > 0.5 else Status.FAILURE

    class Action(py_trees.behaviour.Behaviour):
        def __init__(self, i: int) -> None:
            super().__init__(f"command {i}")
            self.i = i

        def update(self) -> Status:
            world.command = self.i
            return Status.SUCCESS

    children = [
        py_trees.composites.Sequence(f"pair {i}", memory=False, children=[Condition(i), Action(i)])
        for i in range(n)
    ]
    children.append(Action(-1))
    root = py_trees.composites.Selector("arbitrate", memory=False, children=children)
    root.setup_with_descendants()
    return root


def schedule(n: int, workload: str, scenario: str) -> list:
    """The readings, one per tick, cycled: (GRL's, py_trees')."""
    if workload == "bands":
        ranges = [10.0 * n + 5.0] if scenario == "none" else [10.0 * k + 5.0 for k in range(n)]
        return [(r, r) for r in ranges]
    if scenario == "none":
        return [(np.zeros(n), [0.0] * n)]
    out = []
    for k in range(n):
        v = np.zeros(n)
        v[k] = 1.0
        out.append((v, v.tolist()))
    return out


def grl_ticks(rt: Runtime, name: str, inputs: list):
    readings = [g for g, _ in inputs]
    m = len(readings)

    def run(ticks: int) -> None:
        for k in range(ticks):
            rt.set_input(name, readings[k % m])
            rt.step()

    return run


def py_trees_ticks(root, world: _World, inputs: list):
    readings = [p for _, p in inputs]
    m = len(readings)

    def run(ticks: int) -> None:
        for k in range(ticks):
            world.reading = readings[k % m]
            root.tick_once()

    return run


def plain_chain(n: int, workload: str):
    """The same priority chain in plain Python: the first condition that holds wins,
    checked in order with an early exit, else the fallback."""
    if workload == "bands":
        limits = [10.0 * (i + 1) for i in range(n)]

        def command(reading: float) -> int:
            for i, limit in enumerate(limits):
                if reading < limit:
                    return i
            return -1
    else:

        def command(reading: list) -> int:
            for i, x in enumerate(reading):
                if x > 0.5:
                    return i
            return -1

    return command


def plain_ticks(command, world: _World, inputs: list):
    readings = [p for _, p in inputs]
    m = len(readings)

    def run(ticks: int) -> None:
        for k in range(ticks):
            world.reading = readings[k % m]
            world.command = command(world.reading)

    return run


def check_same(rt: Runtime, name: str, root, world: _World, inputs: list) -> None:
    for g, p in inputs * 2:
        rt.set_input(name, g)
        rt.step()
        world.reading = p
        root.tick_once()
        if rt.value("command") != world.command:
            raise AssertionError(f"GRL says {rt.value('command')}, py_trees {world.command}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=20000, help="ticks per run at N = 10")
    args = parser.parse_args()
    try:
        import py_trees  # noqa: F401

        have_py_trees = True
    except ImportError:
        have_py_trees = False
        print("py_trees is not installed (pip install py_trees): GRL and plain Python only")
    print(
        f"{'workload':>8} {'scenario':>9} {'N':>4} {'GRL us/tick':>12} {'plain us/tick':>14} "
        f"{'py_trees us/tick':>17} {'GRL us/node':>12} {'py_trees us/node':>17} "
        f"{'GRL/plain':>10} {'py_trees/GRL':>13}"
    )
    for workload in ("bands", "vector"):
        name = "range" if workload == "bands" else "sensors"
        for scenario in ("rotating", "none"):
            per_n = {}
            for n in (10, 100):
                rt = grl_runtime(n, workload)
                inputs = schedule(n, workload, scenario)
                ticks = max(1000, args.ticks * 10 // n)
                world = _World()
                command = plain_chain(n, workload)
                check_plain(rt, name, command, inputs)
                runs = {"grl": grl_ticks(rt, name, inputs)}
                runs["plain"] = plain_ticks(command, _World(), inputs)
                if have_py_trees:
                    root = py_trees_tree(n, workload, world)
                    check_same(rt, name, root, world, inputs)
                    runs["py_trees"] = py_trees_ticks(root, world, inputs)
                t = interleaved(runs, 5, ticks)
                g, q, p = t["grl"], t["plain"], t.get("py_trees")
                per_n[n] = (g, p, q)
                pt = f"{p:>17.1f} " if p else f"{'-':>17} "
                pn = f"{p / n:>17.2f} " if p else f"{'-':>17} "
                ratio = f"{p / g:>12.0f}x" if p else f"{'-':>13}"
                print(
                    f"{workload:>8} {scenario:>9} {n:>4} {g:>12.2f} {q:>14.2f} {pt}"
                    f"{g / n:>12.3f} {pn}{g / q:>9.1f}x {ratio}"
                )
            g_m = (per_n[100][0] - per_n[10][0]) / 90
            q_m = (per_n[100][2] - per_n[10][2]) / 90
            line = f"{workload:>8} {scenario:>9} {'marginal':>4} {'':>12} {'':>14} "
            if have_py_trees:
                p_m = (per_n[100][1] - per_n[10][1]) / 90
                print(
                    f"{line}{'':>17} {g_m:>12.3f} {p_m:>17.2f} {g_m / q_m:>9.1f}x "
                    f"{p_m / g_m:>12.0f}x   (plain {q_m:.3f} us/node)"
                )
            else:
                print(f"{line}{'':>17} {g_m:>12.3f} (plain {q_m:.3f} us/node)")
    rt = grl_runtime(10, "bands")
    calls = [line for line in rt.generated_source("command").splitlines() if "__f" in line]
    print(f"Python calls per cycle in the arbitration itself: {len(calls)}")


def check_plain(rt: Runtime, name: str, command, inputs: list) -> None:
    for g, p in inputs * 2:
        rt.set_input(name, g)
        rt.step()
        if rt.value("command") != command(p):
            raise AssertionError(f"GRL says {rt.value('command')}, plain Python {command(p)}")


if __name__ == "__main__":
    main()
