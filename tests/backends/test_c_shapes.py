"""Elements of one shape share one function in a large program's C (shapes.py,
docs/c-backend.md "Many plans of one shape"): the traces stay those of the Python back
end cycle for cycle, an error names its own plan, and what cannot be shared stays."""

from __future__ import annotations

import os
import random
import re
import shutil
from pathlib import Path

import pytest
from test_c_program import BOARDS, COMPILERS, build, compiles, harness_trace, program_c

from grl import Runtime

pytestmark = pytest.mark.slow


def plan_a(i: int) -> str:
    """A counter that waits on an input, calls its action and sleeps: constants vary."""
    return f"""
(define-register n{i} 0)
(define-register t{i} 0.0)
(define-action (a{i} (until 0) (gain 1.0))
  (terminate-when (or (>= cycle until) (> x (+ 5.5 {i % 3}))))
  (rt-vector (* gain x) {i * 0.25}))
(define-plan (p{i})
  (while (< n{i} {40 + i})
    (wait (> x {i % 4 - 1.5}))
    (a{i} (+ cycle {1 + i % 5}) {0.5 + i})
    (if (> x 2.0) (set! t{i} (+ t{i} x)) (set! t{i} (- t{i} {i}.5)))
    (sleep {10 * (1 + i % 7)})
    (set! n{i} (+ n{i} {1 + i % 2}))))
(start (p{i}))
"""


def plan_b(i: int) -> str:
    """Another shape: a vector register, a let, no action."""
    return f"""
(define-register v{i} (make-vector 3 0.0))
(define-plan (q{i})
  (while #t
    (let* ((k (modulo cycle 3)) (w (* x {i + 1}.0)))
      (set! v{i} (vector w (+ w {i}) (if (= k 0) 1.0 -1.0))))
    (sleep {20 + i})))
(start (q{i}))
"""


def program(layout: list[tuple[str, int]]) -> str:
    """Runs of plans in order: ("a", 5) is five plans of shape a."""
    parts = ["(define-input x 0.0)\n"]
    i = 0
    for kind, count in layout:
        for _ in range(count):
            parts.append((plan_a if kind == "a" else plan_b)(i))
            i += 1
    outputs = [f"(define-output o{j} n{j})" for j in range(i) if "a" in _kind(layout, j)]
    return "".join(parts) + "\n".join(outputs) + "\n"


def _kind(layout: list[tuple[str, int]], j: int) -> str:
    for kind, count in layout:
        if j < count:
            return kind
        j -= count
    raise IndexError(j)


LAYOUT = [("a", 5), ("b", 4), ("a", 3), ("a", 2), ("b", 2)]
"""Runs of 5 + 4 + 5 shared (the two runs of a meet); the last run of 2 stays."""


@pytest.fixture
def small_parts(monkeypatch):
    """Limits that make these programs large (large.py), as 1,000 plans are."""
    import grl.backends.c.large as large

    monkeypatch.setattr(large, "LINES", 50)
    monkeypatch.setattr(large, "PART", 60)


def recording(path: Path, cycles: int) -> None:
    rows = ["cycle,time,x"]
    for k in range(cycles):
        x = round(random.Random(k).uniform(-3, 8), 3)
        rows.append(f"{k},{round(k * 0.05, 9)!r},{x!r}")
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")


def test_shared_plans_give_grl_runs_trace(grl_cli, tmp_path, small_parts):
    src = tmp_path / "many.grl"
    src.write_text(program(LAYOUT))
    rec = tmp_path / "rec.csv"
    recording(rec, 400)
    exe = build(grl_cli, src, tmp_path / "build")
    c_text = (tmp_path / "build" / "many.c").read_text()
    tables = re.findall(r"_rows\[(\d+)\] = \{", c_text)
    # plans a (5, then 3 + 2 as one run), plans b (4), the actions of the ten plans a
    # (the actions' code comes before the plans'); the last 2 plans b stay as they are
    assert sorted(map(int, tables)) == [4, 5, 5, 10], tables
    assert c_text.count("/* plan q14") == 1 and "/* plan q15" in c_text  # not in a table
    c = harness_trace(exe, rec)
    py = grl_cli("run", src, "--inputs", rec)
    assert py.returncode == 0, py.stderr
    assert c.returncode == 0, c.stderr
    assert len(c.stdout.splitlines()) == 401
    assert c.stdout == py.stdout
    counts = py.stdout.splitlines()[-1].split(",")[2:]
    assert len(set(counts)) > 3  # the plans drifted apart: every row did its own work


def both_back_ends(text: str, source: str) -> tuple[Runtime, Runtime]:
    """The program on the Python back end and on the native one (which must not fall
    back)."""
    py, c = Runtime(dt=0.05), Runtime(dt=0.05, backend="c")
    for rt in (py, c):
        rt.eval(text, source)
    assert hasattr(c.step_function.fn, "native")
    return py, c


def agree(py: Runtime, c: Runtime, inputs: list[dict[str, object]]) -> None:
    """One cycle on each back end for each of `inputs`' settings: every named signal
    the same value after each."""
    names = py.names()
    for k, given in enumerate(inputs):
        for rt in (py, c):
            for name, value in given.items():
                rt.set_input(name, value)
            rt.step()
        for name in names:
            a, b = py.value(name), c.value(name)
            same = bool((a == b).all()) if hasattr(a, "shape") else a == b
            assert same, (k, name, a, b)


def test_shared_plans_on_the_native_step_cycle_for_cycle(small_parts):
    py, c = both_back_ends(program(LAYOUT), "many.grl")
    agree(py, c, [{"x": round(random.Random(k).uniform(-3, 8), 3)} for k in range(300)])


def test_a_shared_plans_error_names_that_plan(small_parts):
    # the seventh plan's count outgrows 64 bits first: its own message, not the first's
    text = "(define-input x 0)\n" + "".join(
        f"(define-register n{i} 1)\n"
        f"(define-plan (p{i}) (while #t (set! n{i} (* n{i} {2 + (i == 6) * 7})) (sleep 1)))\n"
        f"(start (p{i}))\n"
        for i in range(9)
    )
    c = Runtime(dt=0.05, backend="c")
    c.eval(text, "grow.grl")
    assert hasattr(c.step_function.fn, "native")
    with pytest.raises(Exception) as caught:
        c.step(200)
    message = str(caught.value)
    assert "in p6" in message and "grow.grl:" in message, message
    assert "64 bits" in message, message


@pytest.mark.parametrize("mode", ["double", "float"])
def test_shared_plans_compile_warning_free_everywhere(grl_cli, tmp_path, small_parts, mode):
    # every compiler here, strict; the boards where their cross compilers are installed
    src = tmp_path / "many.grl"
    src.write_text(program(LAYOUT))
    extra = ["--float"] if mode == "float" else []
    source = program_c(grl_cli, src, tmp_path / "build", *extra)
    assert "_shape0(" in source.read_text()
    strict = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"]
    promoted = ["-Wdouble-promotion"] if mode == "float" else []
    for cc in COMPILERS:
        compiles([cc, *strict, "-O2", *promoted], source)
    for board in BOARDS.values():
        if mode == "float" and shutil.which(board[0]) is not None:
            compiles([*board, *strict], source)


def test_no_share_keeps_each_plans_own_code(grl_cli, tmp_path, small_parts):
    # for an AVR, whose avr-gcc keeps constant tables in RAM: the copies, the same trace
    src = tmp_path / "many.grl"
    src.write_text(program(LAYOUT))
    rec = tmp_path / "rec.csv"
    recording(rec, 200)
    exe = build(grl_cli, src, tmp_path / "build", "--no-share")
    text = (tmp_path / "build" / "many.c").read_text()
    assert "_shape" not in text and text.count("/* plan p") == 10
    c = harness_trace(exe, rec)
    py = grl_cli("run", src, "--inputs", rec)
    assert c.returncode == 0, c.stderr
    assert c.stdout == py.stdout


def random_program(seed: int) -> str:
    """Runs of plans from three templates, each plan's constants drawn at random: signs,
    integers beyond an int's 16 bits, reals; a register some read and one writes."""
    r = random.Random(seed)
    parts = ["(define-input x 0.0)\n(define-input k 0)\n(define-register shared 0)\n"]
    i = 0
    for run in range(r.randint(3, 6)):
        kind = r.choice("abc") if run else "a"  # the first run is shared whatever follows
        for _ in range(r.randint(1 if run else 3, 5)):
            big = r.choice([3, -7, 40000, -123456, 2**40])
            real = r.choice([0.5, -1.25, 3e5, -2e-3, 7.0])
            if kind == "a":
                parts.append(plan_a(i))
            elif kind == "b":
                parts.append(
                    f"(define-register m{i} {r.randint(-3, 3)})\n"
                    f"(define-plan (b{i})\n"
                    f"  (while #t\n"
                    f"    (wait (> (+ x {real}) {r.uniform(-2, 4):.3f}))\n"
                    f"    (set! m{i} (+ m{i} (modulo (+ k {big}) {r.randint(2, 9)})))\n"
                    f"    (if (> m{i} {r.randint(5, 50)}) (set! shared (+ shared 1)))\n"
                    f"    (sleep {r.choice([0, 10, 35, 120])})))\n"
                    f"(start (b{i}))\n"
                )
            else:
                parts.append(
                    f"(define-register c{i} 0.0)\n"
                    f"(define-action (act{i} (level 0.0))\n"
                    f"  (terminate-when (> x level))\n"
                    f"  (rt-vector (* {real} x) level))\n"
                    f"(define-plan (c{i}p)\n"
                    f"  (while #t\n"
                    f"    (act{i} {r.uniform(-1, 5):.2f})\n"
                    f"    (set! c{i} (+ c{i} (* {real} (if (< shared {r.randint(0, 9)}) 1.0 -1.0))))\n"
                    f"    (sleep {r.choice([10, 60])})))\n"
                    f"(start (c{i}p))\n"
                )
            i += 1
    return "".join(parts)


SEEDS = int(os.environ.get("GRL_SHAPE_SEEDS", "6"))
"""How many random programs (more by hand: GRL_SHAPE_SEEDS=100)."""


@pytest.mark.parametrize("seed", range(SEEDS))
def test_random_runs_of_shared_plans_agree_with_python(small_parts, seed):
    py, c = both_back_ends(random_program(seed), f"random{seed}.grl")
    from grl.backends.c import compile_program

    assert "_shape" in compile_program(c.step_function, "p", every_signal=True).source
    r = random.Random(seed)
    agree(
        py,
        c,
        [{"x": round(r.uniform(-3, 8), 3), "k": r.randint(-50, 50)} for _ in range(150)],
    )
