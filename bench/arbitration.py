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

Both sides are checked to produce the same command every tick before timing; each
figure is the best of three runs. Per node is microseconds per tick divided by N;
"marginal" is the cost of one more pair, (t(100) - t(10)) / 90, which leaves out
the fixed cost of a tick. Ratios are py_trees / GRL. Target (DESIGN.md): GRL at
least 50x faster per node.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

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


def time_grl(rt: Runtime, name: str, inputs: list, ticks: int) -> float:
    best = float("inf")
    m = len(inputs)
    readings = [g for g, _ in inputs]
    for _ in range(3):
        start = time.perf_counter()
        for k in range(ticks):
            rt.set_input(name, readings[k % m])
            rt.step()
        best = min(best, time.perf_counter() - start)
    return best / ticks * 1e6


def time_py_trees(root, world: _World, inputs: list, ticks: int) -> float:
    best = float("inf")
    m = len(inputs)
    readings = [p for _, p in inputs]
    for _ in range(3):
        start = time.perf_counter()
        for k in range(ticks):
            world.reading = readings[k % m]
            root.tick_once()
        best = min(best, time.perf_counter() - start)
    return best / ticks * 1e6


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
        print("py_trees is not installed (pip install py_trees): GRL figures only")
    print(
        f"{'workload':>8} {'scenario':>9} {'N':>4} {'GRL us/tick':>12} "
        f"{'py_trees us/tick':>17} {'GRL us/node':>12} {'py_trees us/node':>17} "
        f"{'ratio':>7}"
    )
    for workload in ("bands", "vector"):
        name = "range" if workload == "bands" else "sensors"
        for scenario in ("rotating", "none"):
            per_n = {}
            for n in (10, 100):
                rt = grl_runtime(n, workload)
                inputs = schedule(n, workload, scenario)
                ticks = max(1000, args.ticks * 10 // n)
                g = time_grl(rt, name, inputs, ticks)
                p = None
                if have_py_trees:
                    world = _World()
                    root = py_trees_tree(n, workload, world)
                    check_same(rt, name, root, world, inputs)
                    p = time_py_trees(root, world, inputs, ticks)
                per_n[n] = (g, p)
                ratio = f"{p / g:>6.0f}x" if p else f"{'-':>7}"
                pt = f"{p:>17.1f} " if p else f"{'-':>17} "
                pn = f"{p / n:>17.2f} " if p else f"{'-':>17} "
                print(
                    f"{workload:>8} {scenario:>9} {n:>4} {g:>12.2f} {pt}{g / n:>12.3f} {pn}{ratio}"
                )
            g_m = (per_n[100][0] - per_n[10][0]) / 90
            if have_py_trees:
                p_m = (per_n[100][1] - per_n[10][1]) / 90
                print(
                    f"{workload:>8} {scenario:>9} {'marginal':>17} {'':>17} {g_m:>12.3f} "
                    f"{p_m:>17.2f} {p_m / g_m:>6.0f}x"
                )
            else:
                print(f"{workload:>8} {scenario:>9} {'marginal':>17} {'':>17} {g_m:>12.3f}")
    rt = grl_runtime(10, "bands")
    calls = [line for line in rt.generated_source("command").splitlines() if "__f" in line]
    print(f"Python calls per cycle in the arbitration itself: {len(calls)}")


if __name__ == "__main__":
    main()
