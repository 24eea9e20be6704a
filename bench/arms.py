"""Computations inside one arm of a signal `if` (grl/compiler/parts.py): 200 muxes whose
arms read a sonar vector by a signal index and by a region, so neither folds into a
conditional expression (a `vector-ref` with a signal index can fail; a region is a
vector), against the same program with every node computed every cycle (the step
function before the arms, generated in this process) and against the same computation
hand-written with `if` statements.

Run: python bench/arms.py (a few seconds). The three functions get the same inputs and
return the 200 values; the script checks they agree, then times them in interleaved
rounds (median of 7 rounds of 300 cycles).
"""

from __future__ import annotations

import random

import numpy as np
from timing import REPEAT, interleaved

import grl.compiler.parts as parts
from grl import Runtime

MUXES = 200
SONAR = [round(300.0 + 97.0 * i % 2000, 1) for i in range(16)]


def network(seed: int = 14) -> list[tuple[float, float, int]]:
    """(threshold, offset, region start) per mux."""
    rng = random.Random(seed)
    return [
        (round(rng.uniform(0, 1), 3), round(rng.uniform(0, 50), 1), rng.randrange(12))
        for _ in range(MUXES)
    ]


def grl_text(muxes: list) -> str:
    lines = [
        f"(define-input sonar (vector {' '.join(map(str, SONAR))}))",
        "(define-input k 3)",
        "(define-input x 0.3)",
    ]
    for s, (t, c, j) in enumerate(muxes):
        near = f"(let ((r (vector-ref sonar k))) (* r (- r {c})))"
        far = f"(vector-min (vector-region sonar {j} 4))"
        lines.append(f"(define-signal a{s} (if (< x {t}) {near} {far}))")
    return "\n".join(lines) + "\n"


def hand_source(muxes: list) -> str:
    body = []
    for s, (t, c, j) in enumerate(muxes):
        body += [
            f"    if x < {t}:",
            "        r = sonar.item(k)",
            f"        a{s} = r * (r - {c})",
            "    else:",
            f"        a{s} = float(sonar[{j}:{j + 4}].min())",
        ]
    names = ", ".join(f"a{s}" for s in range(len(muxes)))
    return "def hand(sonar, k, x):\n" + "\n".join(body) + f"\n    return ({names})\n"


def generated(text: str, arms: bool):
    """The step function of `text`, called with fixed inputs; the values it returns."""
    saved = parts._element_part
    if not arms:
        parts._element_part = lambda part: True  # no arm: every node at the top
    try:
        rt = Runtime(dt=0.01)
        rt.eval(text, "<bench arms>")
    finally:
        parts._element_part = saved
    sf = rt.step_function
    inputs = {"sonar": np.array(SONAR), "k": 3, "x": 0.3}
    inp = [inputs[n.label] for n in sf.network.inputs]
    st = [s.init for s in sf.slots]

    def run(n: int) -> None:
        for c in range(n):
            sf.fn(inp, st, c * 0.01, 0.01, c)

    values, _ = sf.fn(inp, st, 0.0, 0.01, 0)
    return run, [values[sf.roots[f"a{s}"]] for s in range(MUXES)], sf


def measure(repeat: int = REPEAT) -> dict:
    muxes = network()
    text = grl_text(muxes)
    with_arms, got, sf = generated(text, True)
    without, got_without, plain = generated(text, False)
    ns: dict = {}
    exec(compile(hand_source(muxes), "<hand>", "exec"), ns)
    hand = ns["hand"]
    sonar = np.array(SONAR)
    want = list(hand(sonar, 3, 0.3))
    if got != want or got_without != want:
        raise AssertionError("the generated functions and the hand-written one disagree")

    def by_hand(n: int) -> None:
        for _ in range(n):
            hand(sonar, 3, 0.3)

    med = interleaved({"arms": with_arms, "every cycle": without, "hand": by_hand}, repeat)
    med["taken"] = sum(0.3 < t for t, _, _ in muxes)
    med["ifs"] = sf.source.count("    if ")
    med["plain ifs"] = plain.source.count("    if ")
    return med


def main() -> None:
    m = measure()
    print(
        f"{MUXES} muxes, {m['taken']} taking the vector-ref arm; "
        f"{m['ifs']} if statements ({m['plain ifs']} without arms)"
    )
    print(f"{'  arms computed where taken':36} {m['arms']:8.1f} us/cycle")
    print(f"{'  every node every cycle (before)':36} {m['every cycle']:8.1f} us/cycle")
    print(f"{'  hand-written with if statements':36} {m['hand']:8.1f} us/cycle")
    print(
        f"  arms/before = {m['arms'] / m['every cycle']:.2f}, "
        f"arms/hand = {m['arms'] / m['hand']:.2f}"
    )


if __name__ == "__main__":
    main()
