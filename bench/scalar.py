"""The scalar network of bench/step.py: 1000 signals of `+ * min clamp if -` chained at
random over the last 40 signals (fixed seed), against the same computation written
straight-line by hand with Python's builtins.

Run: python bench/scalar.py (a few seconds; bench/step.py runs it too). Both functions
get the same 4 float inputs and return the values of all 1000 named signals (a host may
read any of them); the script checks that they agree, then times them in interleaved
rounds (median of 7 rounds of 300 cycles). Target (issue 14): generated <= 0.8x hand.
"""

from __future__ import annotations

import random

from timing import CYCLES, REPEAT, interleaved

from grl import Runtime

SIGNALS = 1000
WINDOW = 40
INPUTS = 4
SEED = 14


def network(seed: int = SEED) -> list[tuple]:
    """(name, op, args) per signal; args are earlier names or float constants."""
    rng = random.Random(seed)
    names = [f"in{i}" for i in range(INPUTS)]
    out = []
    for k in range(SIGNALS):
        recent = names[-WINDOW:]

        def pick(recent: list = recent) -> str:
            return rng.choice(recent)

        op = rng.choice(["+", "*", "min", "clamp", "if", "-"])
        if op == "*":
            args = (pick(), round(rng.uniform(0.5, 1.0), 3))  # stays finite
        elif op == "clamp":
            args = (pick(), -100.0, 100.0)
        elif op == "if":
            args = (pick(), pick(), pick(), pick())  # (if (< a b) c d)
        else:
            args = (pick(), pick())
        name = f"x{k}"
        out.append((name, op, args))
        names.append(name)
    return out


def grl_text(sigs: list[tuple]) -> str:
    lines = [f"(define-input in{i} 0.0)" for i in range(INPUTS)]
    for name, op, args in sigs:
        if op == "if":
            a, b, c, d = args
            expr = f"(if (< {a} {b}) {c} {d})"
        else:
            expr = f"({op} {' '.join(map(str, args))})"
        lines.append(f"(define-signal {name} {expr})")
    return "\n".join(lines) + "\n"


def hand_source(sigs: list[tuple]) -> str:
    """def hand(inp, st, t, dt, cycle): straight-line Python, as a person would write it."""
    body = [f"    {', '.join(f'in{i}' for i in range(INPUTS))} = inp"]
    for name, op, args in sigs:
        if op == "if":
            a, b, c, d = args
            expr = f"{c} if {a} < {b} else {d}"
        elif op == "min":
            expr = f"min({args[0]}, {args[1]})"
        elif op == "clamp":
            expr = f"min(max({args[0]}, {args[1]}), {args[2]})"
        else:
            expr = f"{args[0]} {op} {args[1]}"
        body.append(f"    {name} = {expr}")
    names = ", ".join(name for name, _, _ in sigs)
    return "def hand(inp, st, t, dt, cycle):\n" + "\n".join(body) + f"\n    return ({names}), []\n"


def measure(repeat: int = REPEAT) -> dict:
    sigs = network()
    rt = Runtime(dt=0.01)
    rt.eval(grl_text(sigs), "<bench scalar network>")
    values = [0.37, -1.25, 2.5, 40.0]
    for i, v in enumerate(values):
        rt.set_input(f"in{i}", v)
    sf = rt.step_function
    inp = [values[int(n.label[2:])] for n in sf.network.inputs]
    st = [s.init for s in sf.slots]
    ns: dict = {}
    exec(compile(hand_source(sigs), "<hand>", "exec"), ns)
    hand = ns["hand"]
    got, _ = sf.fn(inp, st, 0.0, 0.01, 0)
    want, _ = hand(values, [], 0.0, 0.01, 0)
    for k, (name, _op, _args) in enumerate(sigs):
        g = got[sf.roots[name]]
        if not (g == want[k] and type(g) is type(want[k])):
            raise AssertionError(f"{name}: generated {g!r}, hand-written {want[k]!r}")
    rt.step()
    assert rt.value(sigs[-1][0]) == want[-1]

    def loop(fn, inputs, state):
        def run(n: int) -> None:
            for c in range(n):
                fn(inputs, state, c * 0.01, 0.01, c)

        return run

    med = interleaved(
        {"generated": loop(sf.fn, inp, st), "hand": loop(hand, values, [])}, repeat, CYCLES
    )
    lines = [line for line in sf.source.splitlines() if " = " in line]
    return {**med, "lines": len(lines)}


def main() -> None:
    m = measure()
    print(
        f"scalar network: {SIGNALS} signals of + * min clamp if - over the last {WINDOW}; "
        f"{m['lines']} generated lines"
    )
    print(f"{'  generated step function':36} {m['generated']:8.1f} us/cycle")
    print(f"{'  hand-written with builtins':36} {m['hand']:8.1f} us/cycle")
    print(f"  generated/hand = {m['generated'] / m['hand']:.2f}  (target <= 0.8)")


if __name__ == "__main__":
    main()
