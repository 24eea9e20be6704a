"""Priority arbitration in GRL against the same reactive logic in py_trees and in
BehaviorTree.CPP v4, and a plain-Python loop.

Run: python bench/arbitration.py [--ticks T] [--sizes 10,100,1000] [--cpu] (--cpu:
CPU time, for a machine others load; wall time by default). py_trees and
behaviortreepy (BehaviorTree.CPP v4's Python bindings) are the `bench` extra (pip install
-e '.[bench]'); without one of them its columns are "-" and the rest is timed.

The logic: N condition -> action pairs, the first pair whose condition holds wins,
and a fallback when none does. An action sets the command to i. Each tick the host
first hands every side the same sensor reading, ticks it once, and has the command:
- GRL: N binary behaviors under one `behavior-or`; `set_input`, `step()`, then
  `value("command")` (the one output a host reads).
- py_trees: a `Selector` (memory off, so it re-evaluates from the first child every
  tick) of N `Sequence(condition, action)` plus a fallback action, `tick_once()`;
  the conditions read the reading from a Python object, the actions set its command.
- BehaviorTree.CPP, Python callbacks ("BT py"): a `Fallback` of N `Sequence(condition,
  action)` plus a fallback action, from XML, every condition and action a Python callback
  (`register_simple_condition` / `register_simple_action`) doing what py_trees' do;
  `tick_exactly_once()`. BehaviorTree.CPP's Fallback and Sequence restart from their first
  child on every tick whose children all return SUCCESS or FAILURE, as here.
- BehaviorTree.CPP's C++ built-in nodes only ("BT C++"): the same
  Fallback of Sequences with each condition a `ScriptCondition` (`range < 10(i+1)`, or
  `s<i> > 0.5`) and each action a `Script` (`command := i`), both evaluated in C++ on
  the blackboard. The host writes the reading into the blackboard (`set_double`), ticks
  (`tick_exactly_once()`) and reads `command` (`get_int`). This is the same work with
  no Python in the tree: a condition reads a blackboard entry and compares it, an action
  writes one. The bindings' blackboard holds only scalars and the scripting language
  has no indexing, so the vector workload's reading is N entries `s0 ... s<N-1>`, N
  `set_double` calls a tick: what a host of BehaviorTree.CPP pays to hand a vector to
  built-in nodes (the bands workload hands every side one number).
- BehaviorTree.CPP's built-in nodes, a pair as one node ("BT flat"): the fewest nodes
  the built-ins need for this logic, each pair an `AlwaysSuccess` whose `_failureIf`
  precondition is the condition's negation and whose `_onSuccess` script is the action
  (`command := i`): a node visit is most of what a tick of BehaviorTree.CPP costs, so
  this is its floor; the host's part is the same as BT C++'s.

Workloads (the condition of pair i):
- bands: one range sensor, `range < 10 (i + 1)`; the first band the range is in wins
- vector: a vector of N sensors, `sensors[i] > 0.5`
Scenarios:
- rotating: the winner moves through every position, one step per tick (the trees
  and the loop stop at the winner, so on average they visit half the pairs; GRL
  computes every pair every cycle)
- none: no condition holds; the fallback wins (the trees visit every pair)

A plain-Python baseline runs the same priority chain as an early-exit loop over the
conditions (what a careful person would write, with no framework): the limit of what a
tick can cost. Every side is checked to produce the same command every tick before
timing; each figure is the median of 5 interleaved rounds, each round a whole number of
passes over the readings. Per node is microseconds per tick divided by N; "marginal"
is the cost of one more pair between two sizes, (t(100) - t(10)) / 90 and (t(1000) -
t(100)) / 900, which leaves out the fixed cost of a tick. Ratios are GRL / plain and
each tree / GRL.
Targets: GRL at least 50x faster per node than py_trees (DESIGN.md); GRL faster than
BehaviorTree.CPP's C++ built-in nodes (both BT C++ and BT flat) at N = 10 and beyond
(issue 28). bench/tick.py
takes the fixed cost of a GRL tick apart.
"""

from __future__ import annotations

import argparse
import time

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
    """What a tree's Python conditions read (the reading) and its actions set."""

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
    """The readings, one per tick, cycled: (GRL's, the others': a list for a vector)."""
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


def bt_python_tree(n: int, workload: str, world: _World):
    """BehaviorTree.CPP: a Fallback of N Sequence(condition, action) and a fallback
    action, each condition and action a Python callback."""
    import behaviortreepy as bt

    success, failure = bt.NodeStatus.SUCCESS, bt.NodeStatus.FAILURE
    factory = bt.BehaviorTreeFactory()

    def condition(i: int):
        limit = 10.0 * (i + 1)
        if workload == "bands":
            return lambda node: success if world.reading < limit else failure
        return lambda node: success if world.reading[i] > 0.5 else failure

    def action(i: int):
        def act(node):
            world.command = i
            return success

        return act

    for i in range(n):
        factory.register_simple_condition(f"Condition{i}", condition(i))
        factory.register_simple_action(f"Command{i}", action(i))
    factory.register_simple_action("Otherwise", action(-1))
    pairs = "".join(f"<Sequence><Condition{i}/><Command{i}/></Sequence>" for i in range(n))
    return factory.create_tree_from_text(_bt_xml(pairs + "<Otherwise/>"))


def bt_builtin_tree(n: int, workload: str, flat: bool = False):
    """BehaviorTree.CPP's C++ built-in nodes only: the same tree with ScriptCondition
    conditions and Script actions on the blackboard, or `flat`, a pair as one node
    (AlwaysSuccess with a _failureIf precondition and an _onSuccess script); the tree
    and its blackboard."""
    import behaviortreepy as bt

    def holds(i: int) -> str:
        return f"range &lt; {10.0 * (i + 1)}" if workload == "bands" else f"s{i} &gt; 0.5"

    def fails(i: int) -> str:
        return f"range &gt;= {10.0 * (i + 1)}" if workload == "bands" else f"s{i} &lt;= 0.5"

    if flat:
        pairs = "".join(
            f'<AlwaysSuccess _failureIf="{fails(i)}" _onSuccess="command := {i}"/>'
            for i in range(n)
        )
    else:
        pairs = "".join(
            f'<Sequence><ScriptCondition code="{holds(i)}"/>'
            f'<Script code="command := {i}"/></Sequence>'
            for i in range(n)
        )
    tree = bt.BehaviorTreeFactory().create_tree_from_text(
        _bt_xml(pairs + '<Script code="command := -1"/>')
    )
    return tree, tree.root_blackboard()


def _bt_xml(children: str) -> str:
    return (
        '<root BTCPP_format="4"><BehaviorTree ID="Arbitrate">'
        f"<Fallback>{children}</Fallback></BehaviorTree></root>"
    )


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


class Side:
    """One way of ticking: `once(reading)` the command of one tick (to check it), and
    `run(ticks)` the timed loop over the readings."""

    def __init__(self, once, run) -> None:
        self.once = once
        self.run = run


def grl_side(rt: Runtime, name: str, inputs: list) -> Side:
    readings = [g for g, _ in inputs]
    m = len(readings)
    set_input, step, value = rt.set_input, rt.step, rt.value

    def once(reading) -> object:
        set_input(name, reading)
        step()
        return value("command")

    def run(ticks: int) -> None:
        for k in range(ticks):
            set_input(name, readings[k % m])
            step()
            value("command")

    return Side(once, run)


def tree_side(tick, world: _World, inputs: list) -> Side:
    """py_trees or BehaviorTree.CPP with Python callbacks: the reading and the command
    are the world's."""
    readings = [p for _, p in inputs]
    m = len(readings)

    def once(reading) -> object:
        world.reading = reading
        tick()
        return world.command

    def run(ticks: int) -> None:
        for k in range(ticks):
            world.reading = readings[k % m]
            tick()

    return Side(once, run)


def bt_builtin_side(n: int, workload: str, inputs: list, flat: bool = False) -> Side:
    tree, board = bt_builtin_tree(n, workload, flat)
    readings = [p for _, p in inputs]
    m = len(readings)
    tick, set_double, get_int = tree.tick_exactly_once, board.set_double, board.get_int
    if workload == "bands":

        def once(reading) -> object:
            set_double("range", reading)
            tick()
            return get_int("command")

        def run(ticks: int) -> None:
            for k in range(ticks):
                set_double("range", readings[k % m])
                tick()
                get_int("command")

    else:
        keys = [f"s{i}" for i in range(n)]

        def once(reading) -> object:
            for key, x in zip(keys, reading):
                set_double(key, x)
            tick()
            return get_int("command")

        def run(ticks: int) -> None:
            for k in range(ticks):
                for key, x in zip(keys, readings[k % m]):
                    set_double(key, x)
                tick()
                get_int("command")

    return Side(once, run)


def plain_side(command, inputs: list) -> Side:
    readings = [p for _, p in inputs]
    m = len(readings)
    world = _World()

    def run(ticks: int) -> None:
        for k in range(ticks):
            world.reading = readings[k % m]
            world.command = command(world.reading)

    return Side(command, run)


def sides(n: int, workload: str, scenario: str, have: set[str]) -> dict[str, Side]:
    """Every side this machine has, for one row, checked to give the same command as
    the plain loop every tick (two passes over the readings)."""
    inputs = schedule(n, workload, scenario)
    rt = grl_runtime(n, workload)
    out = {
        "GRL": grl_side(rt, "range" if workload == "bands" else "sensors", inputs),
        "plain": plain_side(plain_chain(n, workload), inputs),
    }
    if "py_trees" in have:
        world = _World()
        root = py_trees_tree(n, workload, world)
        out["py_trees"] = tree_side(root.tick_once, world, inputs)
    if "behaviortreepy" in have:
        world = _World()
        out["BT py"] = tree_side(
            bt_python_tree(n, workload, world).tick_exactly_once, world, inputs
        )
        out["BT C++"] = bt_builtin_side(n, workload, inputs)
        out["BT flat"] = bt_builtin_side(n, workload, inputs, flat=True)
    for g, p in inputs * 2:
        want = out["plain"].once(p)
        for name, side in out.items():
            got = side.once(g if name == "GRL" else p)
            if got != want:
                raise AssertionError(
                    f"{workload} {scenario} N={n}: {name} says {got}, plain {want}"
                )
    return out


TREES = ("py_trees", "BT py", "BT C++", "BT flat")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=20000, help="ticks per run at N = 10")
    parser.add_argument("--sizes", default="10,100,1000", help="the values of N")
    parser.add_argument(
        "--cpu", action="store_true", help="CPU time (time.process_time), not wall time"
    )
    args = parser.parse_args()
    clock = time.process_time if args.cpu else time.perf_counter
    sizes = [int(x) for x in args.sizes.split(",")]
    have = set()
    for module in ("py_trees", "behaviortreepy"):
        try:
            __import__(module)
            have.add(module)
        except ImportError:
            print(f"{module} is not installed (pip install -e '.[bench]'): its columns are -")
    cols = ["GRL", "plain", *TREES]
    print(
        f"{'workload':>8} {'scenario':>9} {'N':>8} "
        + " ".join(f"{c + ' us':>10}" for c in cols)
        + f" {'GRL us/node':>11} {'GRL/plain':>9} "
        + " ".join(f"{c + '/GRL':>11}" for c in TREES)
    )
    for workload in ("bands", "vector"):
        for scenario in ("rotating", "none"):
            per_n: dict[int, dict[str, float]] = {}
            for n in sizes:
                runs = sides(n, workload, scenario, have)
                m = len(schedule(n, workload, scenario))
                ticks = -(-max(m, args.ticks * 10 // n) // m) * m  # whole passes
                t = interleaved({k: side.run for k, side in runs.items()}, 5, ticks, clock)
                per_n[n] = t
                print(_row(workload, scenario, f"{n}", t, cols, n))
            for a, b in zip(sizes, sizes[1:]):
                marginal = {k: (per_n[b][k] - per_n[a][k]) / (b - a) for k in per_n[b]}
                print(_row(workload, scenario, f"{a}-{b}", marginal, cols, 1, "/pair"))
    rt = grl_runtime(10, "bands")
    calls = [line for line in rt.generated_source("command").splitlines() if "__f" in line]
    print(f"Python calls per cycle in the arbitration itself: {len(calls)}")


def _row(workload: str, scenario: str, n: str, t: dict, cols: list, per: int, unit="") -> str:
    """One line of the table: the times, GRL per node, then the ratios."""
    g = t["GRL"]
    times = " ".join(f"{t[c]:>10.3f}" if c in t else f"{'-':>10}" for c in cols)
    ratios = " ".join(f"{t[c] / g:>10.1f}x" if c in t else f"{'-':>11}" for c in TREES)
    node = f"{g / per:>11.3f}" if not unit else f"{'':>11}"
    return (
        f"{workload:>8} {scenario:>9} {n:>8} {times} {node} {g / t['plain']:>8.1f}x {ratios}{unit}"
    )


if __name__ == "__main__":
    main()
