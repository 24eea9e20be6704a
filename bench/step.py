"""Benchmark of the generated step function on a 1000-signal network.

Run: python bench/step.py (about 15 s). One network description in Python is
written three ways, all timed in this process with the same inputs and state:

  (a) GRL text loaded with Runtime.eval; its generated step function called
      directly, and rt.step() to show the runtime's own overhead per cycle;
  (b) the anchor: the same computation hand-written as straight-line Python
      (Python source generated here, one statement per named signal, and exec'd);
  (c) a graph interpreter: one Python call per node, in topological order, over
      a list of (op, args) tuples.

Then the scalar network of bench/scalar.py (1000 signals of `+ * min clamp if -`
against the same computation hand-written with builtins) and the wall follower on the
simulator at 100 Hz (bench/wall.py: lateness and per-cycle memory). Every timing is the
median of 7 interleaved rounds of 300 cycles.

Targets (DESIGN.md): a/b <= 1.3, c/a >= 8 (issue 14: a/b <= 0.8 here and on the scalar
network); redefining one signal of the program
until the new step function is in place <= 20 ms; rt.run(hz=100) holds 100 Hz
with p99 lateness < 2 ms. The network: 4 sonar vectors of 16 and 2 scalar inputs;
per block, the minimum over a region of a sonar, a clamp, comparisons, a
vector-ref, abs, min/max, two muxes (`if` with a signal test) and a chained
filter, every tenth of which is an integrator and every tenth a previous.
"""

from __future__ import annotations

import gc
import math
import operator
import re
import statistics
import time

import numpy as np
from timing import interleaved

from grl import Runtime

SONARS = 4
BLOCKS = 100
DT = 0.01

# --- the network, once -----------------------------------------------------------------
# An expression is a signal's name (str), a number, or a tuple (op, arg, ...).


def network() -> tuple[list[tuple[str, object]], list[tuple[str, str, object]]]:
    """(inputs as (name, default), signals as (role, name, expression)), 1000 signals."""
    inputs = [(f"sonar{i}", [3000.0] * 16) for i in range(SONARS)]
    inputs += [("speed", 0.5), ("turn", 0.0)]
    sigs: list[tuple[str, str, object]] = []
    for k in range(BLOCKS):
        sonar, start = f"sonar{k % SONARS}", (k * 5) % 13
        block = [
            (f"r{k}", ("vector-min", ("vector-region", sonar, start, 4))),
            (f"c{k}", ("clamp", f"r{k}", 150.0, 2500.0)),
            (f"n{k}", ("<", f"c{k}", 800.0 + 10.0 * (k % 9))),
            (f"v{k}", ("vector-ref", sonar, (k * 7) % 16)),
            (f"d{k}", ("abs", ("-", f"c{k}", f"v{k}"))),
            (f"m{k}", ("min", f"c{k}", f"c{k - 1}", f"v{k}") if k else ("min", "c0", "v0")),
            (f"f{k}", (">", f"m{k}", 1200.0)),
            (f"s{k}", ("if", f"n{k}", ("*", "speed", 0.5), ("+", "speed", ("/", f"d{k}", 1000.0)))),
            (
                f"x{k}",
                ("if", f"f{k}", ("max", f"s{k}", f"s{k - 1}"), ("-", f"s{k}", "turn"))
                if k
                else ("-", "s0", "turn"),
            ),
        ]
        if k % 10 == 9:
            block.append((f"e{k}", ("integrator", f"x{k}")))
        elif k % 10 == 4:
            block.append((f"e{k}", ("previous", f"x{k}", 0.0)))
        else:
            block.append((f"e{k}", ("*", 0.5, ("+", f"x{k}", f"e{k - 1}") if k else f"x{k}")))
        if k == BLOCKS - 1:
            block = block[:8]  # room for the two outputs
        sigs += [("signal", name, expr) for name, expr in block]
    last = BLOCKS - 1
    sigs.append(("output", "speedout", ("clamp", ("min", f"s{last}", "e98", "x50"), -1.0, 1.0)))
    sigs.append(
        (
            "output",
            "turnout",
            ("clamp", ("+", ("-", f"c{last}", "c0"), ("*", 0.001, "e89")), -100.0, 100.0),
        )
    )
    assert len(sigs) == 1000
    return inputs, sigs


def grl_text(inputs, sigs) -> str:
    def expr(e: object) -> str:
        if isinstance(e, tuple):
            return "(" + " ".join([e[0]] + [expr(a) for a in e[1:]]) + ")"
        return str(e)

    lines = [
        f"(define-input {name} (make-vector {len(d)} {d[0]!r}))"
        if isinstance(d, list)
        else f"(define-input {name} {d!r})"
        for name, d in inputs
    ]
    lines += [f"(define-{role} {name} {expr(e)})" for role, name, e in sigs]
    return "\n".join(lines) + "\n"


# --- (b) the anchor: straight-line Python, as a person would write it -------------------

PY_INFIX = {"+": "+", "-": "-", "*": "*", "/": "/", "<": "<", ">": ">"}


def anchor_source(inputs, sigs) -> tuple[str, list[str]]:
    """def anchor(inp, st, t, dt, cycle) -> (values of every named signal, next state)."""
    state: list[tuple[str, str, object]] = []  # (name, kind, input)

    def py(e: object) -> str:
        if not isinstance(e, tuple):
            return repr(e) if isinstance(e, float) else str(e)
        op, args = e[0], e[1:]
        if op in PY_INFIX:
            return f"({py(args[0])} {PY_INFIX[op]} {py(args[1])})"
        if op in ("min", "max", "abs"):
            return f"{op}({', '.join(py(a) for a in args)})"
        if op == "clamp":
            return f"min(max({py(args[0])}, {py(args[1])}), {py(args[2])})"
        if op == "if":
            return f"({py(args[1])} if {py(args[0])} else {py(args[2])})"
        if op == "vector-region":
            return f"{py(args[0])}[{args[1]}:{args[1] + args[2]}]"
        if op == "vector-min":
            return f"float({py(args[0])}.min())"
        if op == "vector-ref":
            return f"float({py(args[0])}[{args[1]}])"
        raise AssertionError(op)

    body, names = [], []
    for _role, name, e in sigs:
        names.append(name)
        if isinstance(e, tuple) and e[0] in ("integrator", "previous"):
            body.append(f"    {name} = st[{len(state)}]")
            state.append((name, e[0], e[1]))
        else:
            body.append(f"    {name} = {py(e)}")
    nxt = [f"{name} + {x} * dt" if kind == "integrator" else x for name, kind, x in state]
    src = [
        "def anchor(inp, st, t, dt, cycle):",
        f"    {', '.join(n for n, _ in inputs)} = inp",
        *body,
        f"    return ({', '.join(names)}), [{', '.join(nxt)}]",
    ]
    return "\n".join(src) + "\n", names


# --- (c) a graph interpreter: one call per node ----------------------------------------

OPS = {
    "+": operator.add,
    "-": operator.sub,
    "*": operator.mul,
    "/": operator.truediv,
    "<": operator.lt,
    ">": operator.gt,
    "min": min,
    "max": max,
    "abs": abs,
    "clamp": lambda x, lo, hi: min(max(x, lo), hi),
    "if": lambda c, a, b: a if c else b,
    "vector-region": lambda v, s, n: v[s : s + n],
    "vector-min": lambda v: float(v.min()),
    "vector-ref": lambda v, i: float(v[i]),
}


class Graph:
    """Nodes in topological order; one list of values: inputs, state, constants, nodes."""

    def __init__(self, inputs, sigs) -> None:
        self.state = [
            (name, e[0], e[1])
            for _r, name, e in sigs
            if isinstance(e, tuple) and e[0] in ("integrator", "previous")
        ]
        ref: dict[str, tuple] = {name: ("in", i) for i, (name, _) in enumerate(inputs)}
        ref.update((name, ("st", j)) for j, (name, _k, _x) in enumerate(self.state))
        self.consts: list[object] = []
        nodes: list[tuple[object, tuple]] = []

        def node(e: object) -> tuple:
            if isinstance(e, str):
                return ref[e]
            if not isinstance(e, tuple):
                self.consts.append(e)
                return ("k", len(self.consts) - 1)
            args = tuple(node(a) for a in e[1:])
            nodes.append((OPS[e[0]], args))
            return ("n", len(nodes) - 1)

        for _role, name, e in sigs:
            if name not in ref:
                ref[name] = node(e)
        base = {"in": 0, "st": len(inputs)}
        base["k"] = base["st"] + len(self.state)
        base["n"] = base["k"] + len(self.consts)
        at = lambda r: base[r[0]] + r[1]  # noqa: E731
        self.program = [(fn, tuple(at(a) for a in args)) for fn, args in nodes]
        self.out = [at(ref[name]) for _r, name, _e in sigs]
        self.next_of = [(kind, at(ref[name]), at(ref[x])) for name, kind, x in self.state]

    def step(self, inp, st, t, dt, cycle):
        vals = [*inp, *st, *self.consts]
        for fn, args in self.program:
            vals.append(fn(*[vals[i] for i in args]))
        nxt = [
            vals[s] + vals[x] * dt if kind == "integrator" else vals[x]
            for kind, s, x in self.next_of
        ]
        return tuple(vals[i] for i in self.out), nxt


# --- measuring -------------------------------------------------------------------------


def per_cycle_us(run_cycles) -> float:
    """Median of REPEAT runs of CYCLES cycles, in microseconds per cycle."""
    return interleaved({"x": run_cycles})["x"]


def fixed_loop(fn, inp, st):
    def run(n: int) -> None:
        for c in range(n):
            fn(inp, st, c * DT, DT, c)

    return run


def check_same(gen_fn, roots, gen_inp, gen_slots, anchor_fn, a_names, graph, inp):
    """Thread 6 cycles of state through (a), (b), (c); every named value must agree.
    Returns the number of values compared and the anchor's values in the last cycle."""
    st_a = [s.init for s in gen_slots]
    st_b = [0.0] * len(graph.state)
    st_c = [0.0] * len(graph.state)
    checked = 0
    for c in range(6):
        va, st_a = gen_fn(gen_inp, st_a, c * DT, DT, c)
        vb, st_b = anchor_fn(inp, st_b, c * DT, DT, c)
        vc, st_c = graph.step(inp, st_c, c * DT, DT, c)
        for i, name in enumerate(a_names):
            x, y, z = va[roots[name]], vb[i], vc[i]
            if not (same(x, y) and same(y, z)):
                raise AssertionError(
                    f"cycle {c}: {name}: generated {x!r}, anchor {y!r}, interpreter {z!r}"
                )
            checked += 1
    return checked, vb


def same(x: object, y: object) -> bool:
    if isinstance(x, bool) or isinstance(y, bool):
        return bool(x) == bool(y)
    return math.isclose(x, y, rel_tol=1e-12, abs_tol=1e-12)


def main() -> None:
    t_all = time.perf_counter()
    inputs, sigs = network()
    rng = np.random.default_rng(7)
    values = {f"sonar{i}": rng.uniform(100.0, 3000.0, 16) for i in range(SONARS)}
    values.update(speed=0.4, turn=0.1)
    inp = [values[name] for name, _ in inputs]

    text = grl_text(inputs, sigs)
    rt = Runtime(dt=DT)
    t = time.perf_counter()
    rt.eval(text, "<bench 1000 signals>")
    t_load = time.perf_counter() - t
    for name, v in values.items():
        rt.set_input(name, v)
    sf = rt.step_function
    gen_inp = [values[n.label] for n in sf.network.inputs]
    gen_st = [s.init for s in sf.slots]
    lines = sum(1 for line in sf.source.splitlines() if line.startswith("    s"))

    a_src, a_names = anchor_source(inputs, sigs)
    ns: dict = {}
    exec(compile(a_src, "<anchor>", "exec"), ns)
    anchor = ns["anchor"]
    graph = Graph(inputs, sigs)

    checked, last = check_same(sf.fn, sf.roots, gen_inp, sf.slots, anchor, a_names, graph, inp)
    rt.step(6)  # the runtime's own cycles agree too
    for i, name in enumerate(a_names):
        assert same(rt.value(name), last[i]), (name, rt.value(name), last[i])

    print(
        f"network: {len(sigs)} signals, {len(inputs)} inputs, {lines} generated assignments,"
        f" {len(graph.program)} interpreter nodes, {len(sf.slots)} state slots; "
        f"loaded in {t_load * 1e3:.0f} ms"
    )
    print(
        f"correctness: {checked} values agree over 6 cycles in (a), (b), (c); "
        f"speedout={rt.value('speedout'):.4f} turnout={rt.value('turnout'):.4f}"
    )

    t = interleaved(
        {
            "a": fixed_loop(sf.fn, gen_inp, gen_st),
            "step": rt.step,
            "b": fixed_loop(anchor, inp, [0.0] * len(graph.state)),
            "c": fixed_loop(graph.step, inp, [0.0] * len(graph.state)),
        }
    )
    t_a, t_step, t_b, t_c = t["a"], t["step"], t["b"], t["c"]
    print(f"{'(a) generated step function':36} {t_a:8.1f} us/cycle")
    print(f"{'(a) rt.step()':36} {t_step:8.1f} us/cycle  (runtime overhead {t_step - t_a:+.1f} us)")
    print(f"{'(b) hand-written straight-line':36} {t_b:8.1f} us/cycle")
    print(f"{'(c) graph interpreter':36} {t_c:8.1f} us/cycle")
    print(f"a/b = {t_a / t_b:.2f}  (target <= 1.3)")
    print(f"c/a = {t_c / t_a:.2f}  (target >= 8)")
    diagnose(sf, gen_inp, gen_st, anchor, a_src, inp, len(graph.state))
    time_redefine(rt)
    r = rt.run(cycles=300, hz=100)
    print(
        f"real time, 300 cycles at 100 Hz: {r['rate']:.1f} Hz, lateness p99 "
        f"{r['lateness_p99'] * 1e3:.2f} ms, max {r['lateness_max'] * 1e3:.2f} ms "
        f"(target: 100 Hz, p99 < 2 ms)"
    )
    import scalar  # the scalar network, and the wall follower on the simulator
    import wall

    scalar.main()
    wall.main()
    print(f"total {time.perf_counter() - t_all:.0f} s")


def diagnose(sf, gen_inp, gen_st, anchor, a_src: str, inp, n_state: int) -> None:
    """Where the time goes: the generated source with numpy scalars converted by
    float() instead of .item(); the anchor's vector statements alone (numpy calls
    on 16-element arrays: a cost all three ways pay alike); the anchor on lists."""
    src, n = re.subn(r"= (\S+)\.min\(\)\.item\(\)", r"= float(\1.min())", sf.source)
    src, m = re.subn(r"= (\S+\[\d+\])\.item\(\)", r"= float(\1)", src)
    if n + m:
        ns = dict(sf.fn.__globals__)
        exec(compile(src, "<generated, float()>", "exec"), ns)
        t = per_cycle_us(fixed_loop(ns["__grl_step"], gen_inp, gen_st))
        print(
            f"{'  (a) with float() for .item()':36} {t:8.1f} us/cycle  ({n + m} .item() replaced)"
        )
    head, *body = a_src.splitlines()[1:-1]
    vec = [line for line in body if "sonar" in line]
    ns = {}
    exec("def vec(inp, st, t, dt, cycle):\n" + "\n".join([head, *vec]) + "\n", ns)
    t = per_cycle_us(fixed_loop(ns["vec"], inp, [0.0] * n_state))
    print(
        f"{'  (b) its numpy statements alone':36} {t:8.1f} us/cycle  ({len(vec)} of "
        f"{len(body)} statements)"
    )
    # the anchor again with each sonar made a list once per cycle: min over a slice
    # of a list instead of numpy's reduction machinery on a 4-element view
    lists = a_src.replace(
        " = inp\n",
        " = inp\n    "
        + ", ".join(f"sonar{i}" for i in range(SONARS))
        + " = "
        + ", ".join(f"sonar{i}.tolist()" for i in range(SONARS))
        + "\n",
        1,
    )
    lists = re.sub(r"float\((sonar\d\[\d+:\d+\])\.min\(\)\)", r"min(\1)", lists)
    lists = re.sub(r"float\((sonar\d\[\d+\])\)", r"\1", lists)
    ns = {}
    exec(compile(lists, "<anchor on lists>", "exec"), ns)
    st = [0.0] * n_state
    ref, _ = anchor(inp, st, 0.0, DT, 0)
    assert all(same(x, y) for x, y in zip(ns["anchor"](inp, st, 0.0, DT, 0)[0], ref))
    t = per_cycle_us(fixed_loop(ns["anchor"], inp, st))
    print(f"{'  (b) on lists (tolist() per cycle)':36} {t:8.1f} us/cycle")


def time_redefine(rt: Runtime) -> None:
    """rt.eval of one define-signal until the new step function is in place."""
    from grl.compiler.generate import generate
    from grl.compiler.link import link

    times = []
    for i in range(10):
        old = rt.step_function
        gc.collect()
        t = time.perf_counter()
        rt.eval(f"(define-signal c50 (clamp r50 150.0 {2400.0 + i!r}))")
        times.append(time.perf_counter() - t)
        assert rt.step_function is not old
    rt.step()
    assert math.isclose(rt.value("c50"), min(max(rt.value("r50"), 150.0), 2409.0))
    parts = {"link": [], "generate+compile": [], "compile": []}
    for _ in range(3):
        gc.collect()
        t0 = time.perf_counter()
        net = link(rt.table, rt.clocks)
        t1 = time.perf_counter()
        generate(net)
        t2 = time.perf_counter()
        compile(rt.generated_source(), "<recompile>", "exec")
        t3 = time.perf_counter()
        for k, dt in zip(parts, (t1 - t0, t2 - t1, t3 - t2)):
            parts[k].append(dt)
    split = ", ".join(f"{k} {statistics.median(v) * 1e3:.1f}" for k, v in parts.items())
    print(
        f"redefine c50 -> new step function in place: median "
        f"{statistics.median(times) * 1e3:.1f} ms (min {min(times) * 1e3:.1f}, max "
        f"{max(times) * 1e3:.1f}; target <= 20 ms); of it: {split} ms"
    )


if __name__ == "__main__":
    main()
