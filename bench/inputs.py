"""What a host's inputs cost (issue 28, "A host's inputs"): `set_input` of a 16-sonar
reading as a host has it, against the same reading as a float64 array (the fast path
every host had), interleaved in one process, medians.

    python bench/inputs.py [--repeat N]

A float32 array (a simulator or a driver in single precision) and a list or tuple of
Python floats (a host that builds its readings in Python) now take a fast path too:
the same value as the general path makes (tests/runtime/test_input_fast_path.py), a copy
in the input's own dtype, checked for NaN. So does a numpy scalar for a number input (a
pose read out of a simulator's state array: the Python float of its value), timed beside
a Python float.
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from timing import interleaved

from grl import Runtime

PROGRAM = """(define-input sonar (make-vector 16 3000.0))
(define-input heading 0.0)
(define-output near (vector-min sonar))"""


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=15)
    args = p.parse_args()
    rt = Runtime(dt=0.05)
    rt.eval(PROGRAM)
    reading = np.linspace(300.0, 3000.0, 16)
    given = {
        "float64 array (baseline)": reading,
        "float32 array": reading.astype(np.float32),
        "list of floats": reading.tolist(),
        "tuple of floats": tuple(reading.tolist()),
        "float64 array + step": reading,
        "heading: a Python float": 0.25,
        "heading: a numpy float64": np.float64(0.25),  # state[2, 0] of a simulator's array
    }

    def runner(value, step: bool = False):
        name = "heading" if not isinstance(value, (np.ndarray, list, tuple)) else "sonar"

        def run(n: int) -> None:
            for _ in range(n):
                rt.set_input(name, value)
                if step:
                    rt.step()

        return run

    runs = {name: runner(v, name.endswith("step")) for name, v in given.items()}
    times = interleaved(runs, repeat=args.repeat, cycles=2000)
    base = times["float64 array (baseline)"]
    print(f"set_input of 16 sonar readings ({args.repeat} interleaved rounds, medians)")
    for name, t in times.items():
        print(f"  {name:<26} {t:6.2f} µs  {t / base:4.2f}x")


if __name__ == "__main__":
    main()
