"""The C back end against the Python one over every run-time operator (SPEC §3, §5, §6,
§8.1): each operator, state element and arbitration applied to arguments of every kind
that C holds, as tests/compiler/test_operator_sweep.py applies them. A case the Python
back end links and runs is either refused by the C back end (a located LinkError) or
gives the same value, cycle for cycle, on varied inputs: the accepted cases are one
program, run by `Runtime(backend="c")` and by the Python step function side by side.

A C compiler builds the program: the slow tier."""

from __future__ import annotations

import itertools
import math
import os
import shutil
import subprocess

import numpy as np
import pytest

from grl import Runtime
from grl.backends.c import Refused, compile_program
from grl.errors import GrlError

pytestmark = pytest.mark.slow

PRELUDE = """
(define-input s 1.0)
(define-input n 3)
(define-input b #f)
(define-input v (make-vector 4 1.0))
(define-input bv (make-vector 4 #f))
(define-signal g (rt-vector s 1.0))
(define-signal h (behavior b (rt-vector s 0.0)))
"""
KINDS = ["s", "n", "b", "v", "bv", "g", "h", "2", "0.5", "-1", "#t", "+nan.0", "#(1 2)"]
PAIRS = ["s", "n", "b", "v", "g", "2", "0.5", "-1", "#t"]
OPERATORS = """
+ - * / quotient remainder modulo abs min max floor ceiling round truncate sqrt exp log
sin cos tan asin acos atan expt square exact inexact = < > <= >= not eq? eqv? equal?
zero? positive? negative? even? odd? clamp
vector-ref vector-length vector-max vector-min vector-arg-max vector-arg-min vector-reduce
vector-region vector-region-circular vector-min-region vector
behavior activation-level motor-vector behavior-or behavior-max behavior-+ weighted-sum
behavior-average suppress inhibit rt-vector xy-vector rt-vector-rotation xy-vector-y if
previous integrator latch rising-edge falling-edge toggle true-time
""".split()
THREE = {
    "+",
    "-",
    "*",
    "min",
    "max",
    "<",
    "=",
    "clamp",
    "if",
    "latch",
    "vector-region",
    "vector-region-circular",
    "vector-min-region",
    "vector",
    "behavior-average",
}
"""The operators tried with three arguments too (every kind at every place)."""
CYCLES = 24


def inputs(k: int) -> dict[str, object]:
    """Cycle k's inputs: signs, zeros, large and small values, edges of b."""
    s = [1.0, -2.5, 0.0, 3.75, -0.0, 1e6, 0.5, -1e-3][k % 8]
    n = [3, -4, 0, 7, 12, -1, 2][k % 7]
    vec = np.array([((k * 7 + j * 3) % 11) - 4.5 for j in range(4)])
    return {
        "s": s,
        "n": n,
        "b": (k // 3) % 2 == 1,
        "v": vec,
        "bv": np.array([(k + j) % 3 == 0 for j in range(4)]),
    }


def cases() -> list[str]:
    out = []
    for op in OPERATORS:
        lists = [(), *[(a,) for a in KINDS], *itertools.product(PAIRS, repeat=2)]
        if op in THREE:
            lists += list(itertools.product(["s", "n", "v", "b"], repeat=3))
        out += [f"({op}{''.join(' ' + a for a in args)})" for args in lists]
    return out


def sorted_cases(rt: Runtime) -> tuple[list[str], int]:
    """The cases the Python back end links and runs (in `rt`, one definition of `a` after
    another, as the compiler's sweep does) that the C back end accepts, and how many it
    refuses (each with a location)."""
    accepted, refused = [], 0
    for text in cases():
        try:
            rt.eval(f"(define-signal a {text})")
            for k in range(CYCLES):
                for name, x in inputs(k).items():
                    rt.set_input(name, x)
                rt.step()
        except GrlError:
            continue
        try:
            compile_program(rt.step_function, "case", every_signal=True)
        except Refused as e:
            assert e.span is not None, f"{text}: {e} has no location"
            refused += 1
            continue
        accepted.append(text)
    return accepted, refused


MATH = {"sqrt", "exp", "log", "sin", "cos", "tan", "asin", "acos", "atan", "expt"}
"""Over a vector, Python computes these with numpy's own implementations, C with the C
library's (as Python's math does for scalars): they may differ in the last bit."""


def same(a: object, b: object, ulps: int = 0) -> bool:
    """The same value: the same kind (a boolean is not a number), equal numbers (NaN
    with NaN), within `ulps` units in the last place of a float."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        if a.shape != b.shape or (a.dtype == bool) != (b.dtype == bool):
            return False
        return all(same(x, y, ulps) for x, y in zip(a.tolist(), b.tolist()))
    if hasattr(a, "values") and hasattr(b, "values"):  # a group's value
        pairs = zip(a.values, b.values)
        return type(a) is type(b) and all(same(x, y, ulps) for x, y in pairs)
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a):
        return math.isnan(b)
    if ulps and isinstance(a, float) and isinstance(b, float) and a != b:
        return abs(a - b) <= ulps * math.ulp(max(abs(a), abs(b)))
    return a == b


def has_vector(x: object) -> bool:
    return isinstance(x, np.ndarray) or any(has_vector(p) for p in getattr(x, "values", ()))


def test_every_operator_case_c_accepts_gives_pythons_values(tmp_path, monkeypatch):
    monkeypatch.setenv("GRL_CACHE", str(tmp_path / "cache"))
    probe = Runtime(dt=0.05)
    probe.eval(PRELUDE)
    accepted, refused = sorted_cases(probe)
    assert len(accepted) > 1000, (len(accepted), refused)  # the sweep covers the operators
    program = PRELUDE + "".join(f"(define-signal c{i} {t})\n" for i, t in enumerate(accepted))
    py, c = Runtime(dt=0.05), Runtime(dt=0.05, backend="c")
    py.eval(program, "sweep.grl")
    c.eval(program, "sweep.grl")
    assert c.step_function.fn is not py.step_function.fn
    names = [f"c{i}" for i in range(len(accepted))]
    inexact: set[str] = set()
    for k in range(CYCLES):
        for rt in (py, c):
            for name, x in inputs(k).items():
                rt.set_input(name, x)
            rt.step()
        wrong = []
        for text, name in zip(accepted, names):
            a, b = py.value(name), c.value(name)
            if same(a, b):
                continue
            if text[1:].split(" ")[0] in MATH and has_vector(a) and same(a, b, ulps=1):
                inexact.add(text)
                continue
            wrong.append(f"{text}: Python {a!r}, C {b!r}")
        assert not wrong, f"cycle {k}:\n" + "\n".join(wrong[:20])
    # numpy's vector math and the C library's differ in the last bit in a few cases only
    assert len(inexact) < 20, sorted(inexact)


@pytest.mark.parametrize("cc", [c for c in ("gcc", "clang") if shutil.which(c)])
def test_every_operator_case_is_warning_free_c(tmp_path, cc):
    """The sweep as one program's C, double and --float, under -Werror -pedantic (and,
    in float, -Wdouble-promotion: nothing computed in double)."""
    probe = Runtime(dt=0.05)
    probe.eval(PRELUDE)
    accepted, _ = sorted_cases(probe)
    rt = Runtime(dt=0.05)
    rt.eval(PRELUDE + "".join(f"(define-signal c{i} {t})\n" for i, t in enumerate(accepted)))
    for single in (False, True):
        program = compile_program(rt.step_function, "sweep", single=single, source="sweep.grl")
        folder = tmp_path / ("float" if single else "double")
        folder.mkdir()
        for name, text in program.files.items():
            (folder / name).write_text(text)
        flags = ["-std=c99", "-O1", "-Wall", "-Wextra", "-Werror", "-pedantic"]
        flags += ["-Wdouble-promotion"] if single else []
        done = subprocess.run(
            [cc, *flags, "-c", str(folder / "sweep.c"), "-o", os.devnull],
            capture_output=True, text=True, timeout=300,
        )  # fmt: skip
        assert done.returncode == 0, done.stderr[:2000]
