"""`Runtime(backend="c")` through the public API: the same programs run by the Python
and the C back end, traces of every named signal equal cycle for cycle; redefinition
keeping state; a program the C back end refuses falling back, said once; a failing
cycle's error and its commit of nothing; no C compiler, a clear error.

Compiling C starts the compiler (gcc), so the module is in the slow tier; the programs
compile once into a cache folder the module shares."""

from __future__ import annotations

import logging
import re
import shutil
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

from grl import GroupValue, Runtime
from grl.backends.c.native import FallbackWarning
from grl.bundled import EXAMPLES
from grl.errors import GrlError, MotorFault, RunError
from grl.sim import Simulation, load_world

pytestmark = pytest.mark.slow

if shutil.which("cc") is None and shutil.which("gcc") is None:  # CI has gcc
    pytest.skip("no C compiler (cc or gcc) on PATH", allow_module_level=True)

ROOT = Path(__file__).resolve().parents[2]
PROGRAMS = [p.stem for p in sorted(EXAMPLES.glob("*.grl")) if not p.name.endswith(".test.grl")]
CYCLES = 400  # 20 s at dt = 0.05


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("grl-cache")


@pytest.fixture(autouse=True)
def _cache(cache, monkeypatch):
    monkeypatch.setenv("GRL_CACHE", str(cache))


def native(rt: Runtime) -> bool:
    """Whether the running program runs on the C back end."""
    return hasattr(rt.step_function.fn, "native")


def same(a: object, b: object) -> bool:
    """Exactly equal, as a host sees the values: the same kind (a boolean is not a
    number), equal numbers (NaN equal to NaN), vectors of the same dtype and elements,
    groups of the same type and fields."""
    if isinstance(a, GroupValue) or isinstance(b, GroupValue):
        return (
            isinstance(a, GroupValue)
            and isinstance(b, GroupValue)
            and a.fields == b.fields
            and all(same(x, y) for x, y in zip(a.values, b.values))
        )
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (
            isinstance(a, np.ndarray)
            and isinstance(b, np.ndarray)
            and a.dtype == b.dtype
            and np.array_equal(a, b, equal_nan=a.dtype.kind == "f")
        )
    if (type(a) is bool) != (type(b) is bool):
        return False
    if a is None or b is None:
        return a is b
    return a == b or (a != a and b != b)


def assert_same_traces(py, c) -> None:
    assert py.names == c.names
    assert len(py.rows) == len(c.rows)
    for row_p, row_c in zip(py.rows, c.rows):
        for name, a, b in zip(["cycle", "time", *py.names], row_p, row_c):
            assert same(a, b), f"cycle {row_p[0]}: {name} is {a!r} in Python, {b!r} in C"


def both(text: str | None = None, path: str | None = None, dt: float = 0.05):
    out = []
    for backend in ("python", "c"):
        rt = Runtime(dt=dt, backend=backend)
        if path is not None:
            rt.load(path)
        if text is not None:
            rt.eval(text, "prog.grl")
        out.append(rt)
    return out


@pytest.mark.parametrize("name", PROGRAMS)
def test_every_bundled_example_runs_the_same_on_both_back_ends(name):
    py, c = both(path=str(EXAMPLES / f"{name}.grl"))
    assert native(c), f"{name} fell back to the Python back end"
    names = py.names()
    assert c.names() == names
    traces = [rt.trace(names) for rt in (py, c)]
    if "base" in names:  # a robot program: each drives the simulated robot in the arena
        sims = [Simulation(rt, load_world("arena")) for rt in (py, c)]
        for _ in range(CYCLES):
            for sim in sims:
                sim.step()
        assert sims[0].robot.x == sims[1].robot.x and sims[0].robot.y == sims[1].robot.y
    else:  # a library (go-to): its inputs set by hand, its action started by the host
        for k in range(CYCLES):
            for rt in (py, c):
                for d in rt.definitions():
                    if d.role == "input" and type(d.default) is float:
                        rt.set_input(d.name, 10.0 * k + 300.0 * np.sin(0.01 * k * len(d.name)))
                if k % 100 == 10:
                    rt.start("go-to", 2000.0 + k, -500.0)
                rt.step()
    assert_same_traces(*traces)
    assert py.cycle == c.cycle == CYCLES


def test_vector_inputs_booleans_integers_and_groups_are_read_and_fed_as_in_python():
    program = """
(define-input sonar (make-vector 8 3000.0))
(define-input bumper #f)
(define-input ticks 0)
(define-signal near (vector-min sonar))
(define-signal scaled (* sonar 0.5))
(define-signal blocked (or bumper (< near 400)))
(define-signal twice (* 2 ticks))
(define-signal odd (odd? ticks))
(define-signal since (true-time blocked))
(define-signal before (previous near 0.0))
(define-output base (rt-vector (if blocked 0.5 0.0) (if blocked 0.0 300.0)))
"""
    py, c = both(program)
    assert native(c)
    traces = [rt.trace(py.names()) for rt in (py, c)]
    rng = np.random.default_rng(29)
    for k in range(300):
        sonar = rng.uniform(100.0, 3000.0, 8)
        for rt in (py, c):
            if k % 3 == 0:
                rt.set_input("sonar", sonar)
            rt.set_input("bumper", k % 17 < 3)
            rt.set_input("ticks", k * 7 - 1000)
            rt.step()
    assert_same_traces(*traces)
    assert type(c.value("twice")) is int and type(c.value("odd")) is bool
    assert isinstance(c.value("scaled"), np.ndarray) and c.value("scaled").dtype == np.float64


COUNTER = """
(define-input speed 1.0)
(define-input tick 1.0)
(define-signal count (integrator tick 0.0))
(define-signal dist (integrator speed 0.0))
(define-signal last-speed (previous speed 0.0))
(define-signal shown (* count 2))
"""
FEEDBACK = """
(define-signal count)
(define-signal count (+ (previous count 0) 1))
"""


def test_a_redefinition_on_the_c_back_end_keeps_the_state_as_python_does():
    py, c = both(COUNTER, dt=0.5)  # (the integrator of 1.0 counts half cycles exactly)
    traces = [rt.trace(["count", "dist", "last-speed", "shown"]) for rt in (py, c)]
    for rt in (py, c):
        rt.step(50)
        rt.eval("(define-signal shown (+ count 100))")  # the state: untouched
        rt.set_input("speed", 2.5)
        rt.step(50)
        rt.eval("(define-signal dist (integrator tick 0.0))")  # another integrator
        rt.step(50)
    assert native(c)
    assert c.value("count") == 74.5 and c.value("shown") == 174.5
    assert_same_traces(*traces)


def test_a_counter_fed_back_through_previous_runs_native():
    py, c = both(FEEDBACK)
    assert native(c), "the C back end could not compile a counter fed back through previous"
    for rt in (py, c):
        rt.step(10)
        rt.eval("(define-signal count (+ (previous count 0) 2))")
        rt.step(10)
    assert c.value("count") == py.value("count") == 30


def test_the_history_of_a_native_program_replays_its_cycles():
    py, c = both(COUNTER)
    for rt in (py, c):
        rt.keep_history(10.0)
        rt.step(20)
        rt.set_input("speed", -1.0)
        rt.step(20)
    for cycle in (0, 5, 25, 39):
        assert c.history.value(cycle, "dist") == py.history.value(cycle, "dist")
    for rt in (py, c):
        rt.rewind(15)
        rt.step(5)
    assert c.cycle == py.cycle == 30
    assert c.value("count") == py.value("count")
    assert c.value("dist") == py.value("dist")
    assert c.value("last-speed") == py.value("last-speed") == -1.0


def test_the_inputs_a_rewind_puts_back_reach_the_next_native_cycle():
    # the Runtime's own native cycles load the inputs struct only when an input changed:
    # a rewind changes them without set_input
    py, c = both(COUNTER)
    for rt in (py, c):
        rt.keep_history(10.0)
        for k in range(30):
            rt.set_input("speed", float(k))
            rt.step()
        rt.rewind(20)  # to cycle 10, whose speed was 10.0 (29.0 until now)
        rt.step(2)
    assert c.value("last-speed") == py.value("last-speed") == 10.0
    assert c.value("dist") == py.value("dist")
    for rt in (py, c):
        rt.set_input("speed", 2.5)
        rt.step(2)
    assert c.value("last-speed") == py.value("last-speed") == 2.5
    assert c.value("dist") == py.value("dist")


def test_inputs_a_host_thread_sets_while_the_loop_runs_reach_the_native_cycle():
    # set_input does not take the Runtime's lock: the flag it raises is cleared before
    # the inputs are loaded, so a change made meanwhile is loaded at the next cycle
    c = Runtime(dt=0.05, backend="c")
    c.eval(COUNTER, "prog.grl")
    assert native(c)
    stop = threading.Event()
    seen: list[float] = []

    def loop() -> None:
        while not stop.is_set():
            c.step()
            seen.append(c.value("last-speed"))

    stepping = threading.Thread(target=loop)
    stepping.start()
    for k in range(3000):
        c.set_input("speed", float(k))
    stop.set()
    stepping.join()
    c.step(2)
    assert c.value("last-speed") == 2999.0
    assert seen == sorted(seen)  # each cycle read one of the values set, in their order


def test_a_refused_program_falls_back_to_python_and_says_so_once(caplog):
    caplog.set_level(logging.INFO, logger="grl")
    c = Runtime(dt=0.05, backend="c")
    with pytest.warns(FallbackWarning) as told:
        c.eval(
            "(define-signal mode 'cruise)\n(define-input one 1.0)\n(define-signal n (integrator one))",
            "sym.grl",
        )
    assert len(told) == 1
    message = str(told[0].message)
    assert message == (
        "the C back end cannot compile this program: sym.grl:1:1: a symbol: C holds "
        "booleans, integers, reals and vectors of them (cruise); it runs on Python"
    )
    assert not native(c)
    c.step(3)
    assert c.value("mode").name == "cruise" and c.value("n") == 0.1
    with warnings.catch_warnings():
        warnings.simplefilter("error", FallbackWarning)  # said once: not again
        c.eval("(define-signal m (* 2 n))")
        c.step()
    assert c.value("m") == 0.30000000000000004
    assert [r.levelname for r in caplog.records if "cannot compile" in r.message] == ["WARNING"]
    c.eval("(define-signal mode 3)")  # C can hold it now: native again, the state kept
    assert native(c)
    c.step()
    assert c.value("n") == 0.2 and c.value("mode") == 3


def test_an_error_in_a_cycle_is_the_python_back_ends_and_commits_nothing():
    program = """(define-input i 0)
(define-input v (vector 1.0 2.0 3.0))
(define-input one 1.0)
(define-signal n (integrator one))
(define-signal x (vector-ref v i))
"""
    py, c = both(program)
    assert native(c)
    errors = {}
    for rt in (py, c):
        rt.step(4)
        rt.set_input("i", 7)
        with pytest.raises(RunError) as e:
            rt.step()
        errors[rt.backend] = e.value
        assert rt.cycle == 4 and rt.value("n") == pytest.approx(0.15)
        rt.set_input("i", 2)
        rt.step()
    assert c.value("n") == py.value("n") and c.cycle == 5
    assert c.value("x") == 3.0
    # the same error: a failed native cycle is run again on Python for its message, which
    # names the index (C's is a constant of the generated program)
    assert errors["c"].format() == errors["python"].format()
    assert (
        errors["c"]
        .format()
        .startswith(
            "prog.grl:5:1: run-time error: cycle 4: computing x failed: "
            "vector-ref: index 7 is out of range for a vector of 3"
        )
    )


def test_a_real_into_an_integer_input_is_refused_naming_the_input_and_its_place():
    py, c = both("(define-input n 3)\n(define-signal m (+ n 1))\n")
    assert native(c)
    for rt in (py, c):
        rt.step()
        rt.set_input("n", 2.5)
    py.step()
    assert py.value("m") == 3.5  # Python's signals hold any number
    with pytest.raises(RunError) as e:
        c.step()
    assert e.value.format() == (
        "run-time error: cycle 1 failed: input n (defined at prog.grl:1:1): the C back end "
        "holds a 64-bit integer here, not 2.5: its initial value is an integer (define it "
        "with 3.0, not 3, for any number)"
    )
    assert c.cycle == 1  # nothing of the cycle committed
    c.set_input("n", 2)
    c.step()
    assert c.value("m") == 3


def test_the_step_function_takes_for_a_boolean_input_what_cffi_takes():
    # a host calling the step function itself: a bool, a numpy bool, 0 or 1, nothing else
    # (the inputs are packed in one call whose `?` would take anything by its truth)
    c = Runtime(backend="c")
    c.eval("(define-input b #f)\n(define-input x 0.0)\n(define-signal y (if b x 1.0))\n", "p.grl")
    fn, state = c.step_function.fn, c.committed_state
    for good, y in ((True, 3.0), (np.bool_(True), 3.0), (1, 3.0), (0, 1.0), (False, 1.0)):
        values, _ = fn([good, 3.0], state, 0.0, 0.01, 0)
        assert values[c.step_function.roots["y"]] == y, good
    for bad in (2, None, "yes", 1.0):
        with pytest.raises(GrlError) as e:
            fn([bad, 3.0], state, 0.0, 0.01, 0)
        assert str(e.value) == (
            f"error: input b (defined at p.grl:1:1): the C back end holds a boolean here, "
            f"not {bad!r}"
        )


def test_without_a_c_compiler_a_runtime_on_the_c_back_end_is_a_clear_error(monkeypatch):
    monkeypatch.setenv("CC", "/nonexistent/cc")
    with pytest.raises(GrlError) as e:
        Runtime(backend="c")
    assert str(e.value) == (
        'error: Runtime(backend="c") needs a C compiler: /nonexistent/cc not found '
        '(install gcc or clang, set CC, or use backend="python")'
    )
    Runtime(backend="python")  # the Python back end needs none


def test_a_build_that_refuses_march_native_is_built_portable(tmp_path, monkeypatch):
    # a compiler that takes -march=native alone but not in a real build (as a Python
    # built for two architectures at once may): the program is built without it
    real = shutil.which("cc") or shutil.which("gcc")
    assert real is not None
    cc = tmp_path / "picky-cc"
    log = tmp_path / "calls"
    cc.write_text(
        "#!/bin/sh\n"
        f'echo "$*" >> {log}\n'
        'case " $* " in *" -E "*) ;; *" -march=native "*) echo "picky-cc: no" >&2; exit 1;; esac\n'
        f'exec {real} "$@"\n'
    )
    cc.chmod(0o755)
    monkeypatch.setenv("CC", str(cc))
    monkeypatch.setenv("GRL_CACHE", str(tmp_path / "cache"))
    py, c = both("(define-input x 1.5)\n(define-signal y (* x 3.0))\n")
    assert native(c)
    for rt in (py, c):
        rt.step()
    assert c.value("y") == py.value("y") == 4.5
    calls = log.read_text().splitlines()
    assert any("-march=native" in x and "-E" not in x for x in calls)  # tried, refused
    assert any("-march=native" not in x and " -c " in f" {x} " for x in calls)  # built


def test_a_back_end_that_is_not_one_of_the_two_is_a_value_error():
    with pytest.raises(ValueError, match='backend must be "python" or "c", not \'rust\''):
        Runtime(backend="rust")


def test_the_host_calls_read_a_native_program_as_they_read_a_python_one():
    py, c = both(path=str(EXAMPLES / "patrol.grl"))
    assert native(c)
    seen = {"python": [], "c": []}
    for rt in (py, c):
        rt.on_output("base", seen[rt.backend].append)
    samplers = [rt.sampler(["base", "visited", "pose-x"], ["patrol", "go-to"]) for rt in (py, c)]
    sims = [Simulation(rt, load_world("arena")) for rt in (py, c)]
    for k in range(300):
        for sim in sims:
            sim.step()
        assert c.running("patrol") == py.running("patrol")
        assert c.running("go-to") == py.running("go-to")
        assert c.plan_state("patrol") == py.plan_state("patrol")
        a, b = (read() for read in samplers)
        assert all(same(x, y) for x, y in zip(a, b)), (k, a, b)
        assert all(same(x, y) for x, y in zip(py.committed_state, c.committed_state))
    assert c.value("visited") == py.value("visited") > 0
    assert all(same(a, b) for a, b in zip(seen["python"], seen["c"])) and len(seen["c"]) == 300
    for rt in (py, c):
        rt.stop("patrol")
        rt.step()
    assert not c.running("patrol") and not py.running("patrol")
    assert same(c.zero_value("base"), py.zero_value("base"))


def test_a_motor_command_that_is_not_finite_is_the_same_fault_on_both_back_ends():
    program = """(define-input gain 1.0)
(define-input one 1.0)
(define-signal n (integrator one))
(define-output base (rt-vector 0.0 (/ 100.0 gain)))
"""
    py, c = both(program)
    faults = []
    for rt in (py, c):
        rt.require_finite("base")
        rt.step(2)
        rt.set_input("gain", 0.0)
        with pytest.raises(MotorFault) as e:
            rt.step()
        faults.append(e.value.format())
        assert rt.cycle == 2 and rt.value("n") == pytest.approx(0.05)
    assert faults[0] == faults[1]
    assert faults[1].startswith("prog.grl:4:1: run-time error: cycle 2: the motor command base")


def test_a_compiler_that_fails_is_a_clear_error_and_the_program_before_runs_on(monkeypatch):
    c = Runtime(dt=0.05, backend="c")
    c.eval(COUNTER, "prog.grl")
    c.step(3)
    monkeypatch.setenv("CC", "false")  # there, and fails on everything
    with pytest.raises(GrlError) as e:
        c.eval("(define-signal shown (+ count 7))")
    assert e.value.format().startswith("error: the C compiler (false) failed on the program's C")
    assert "\n" not in e.value.format()
    c.step()
    assert native(c) and c.value("shown") == 2 * c.value("count")  # the program before


def test_a_history_replayed_while_another_thread_runs_the_cycles_is_the_cycles_own():
    py, c = both(COUNTER)
    for rt in (py, c):
        rt.keep_history(200.0)  # 4,000 cycles: none of the first 200 is dropped below
        for k in range(200):
            rt.set_input("speed", 0.01 * k * k)
            rt.step()
    want = [py.history.value(k, "dist") for k in range(200)]
    stepping = threading.Thread(target=lambda: c.step(400))
    stepping.start()
    got = []
    while stepping.is_alive() or not got:  # replays (native calls) beside the cycles
        got = [c.history.value(k, "dist") for k in range(0, 200, 7)]
        assert got == want[::7]
    stepping.join()
    assert c.cycle == 600
    py.step(400)
    assert c.value("dist") == py.value("dist")


MATH = """(define-input v (make-vector 64 0.0))
(define-input x 0.0)
(define-signal vs (sin v))
(define-signal ve (exp v))
(define-signal vl (log (+ 3.5 v)))
(define-signal va (atan v))
(define-signal vq (sqrt (abs v)))
(define-signal xs (sin x))
(define-signal xe (exp x))
(define-signal xl (log (+ 3.5 x)))
(define-signal xa (atan x 2.0))
(define-signal xc (cos x))
"""


def test_math_functions_agree_exactly_on_scalars_and_to_one_ulp_on_vectors():
    """Scalars call the C library on both back ends: equal. Over a vector Python calls
    numpy's own exp/log/atan/sin, C the C library's per element: exp, log and atan
    differ in the last bit for some arguments (numpy's SIMD loops), never by more;
    sqrt is correctly rounded in both: equal."""
    py, c = both(MATH)
    assert native(c)
    rng = np.random.default_rng(29)
    ulps = dict.fromkeys(["vs", "ve", "vl", "va", "vq"], 0.0)
    for _ in range(300):
        v = rng.uniform(-3.0, 3.0, 64)
        for rt in (py, c):
            rt.set_input("v", v)
            rt.set_input("x", float(v[0]))
            rt.step()
        for name in ("xs", "xe", "xl", "xa", "xc"):
            assert same(py.value(name), c.value(name)), name
        for name in ulps:
            a, b = py.value(name), c.value(name)
            ulps[name] = max(ulps[name], float(np.max(np.abs(a - b) / np.spacing(np.abs(a)))))
    assert ulps["vq"] == 0.0, ulps  # sqrt is correctly rounded in both
    assert max(ulps.values()) <= 1.0, ulps


# --- --backend c on the command line ------------------------------------------------------


def grl(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "grl", *args],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=ROOT,
    )


def test_grl_run_and_grl_sim_on_the_c_back_end_print_what_python_prints(tmp_path):
    recording, again = tmp_path / "c.csv", tmp_path / "python.csv"
    sim = ("sim", "wall-follow", "--seconds", "10", "--record")
    made = grl(*sim, str(recording), "--backend", "c")
    python = grl(*sim, str(again))
    assert made.returncode == 0 and python.returncode == 0, made.stderr + python.stderr
    # the summary and every recorded input: the same run, to the millimetre
    assert made.stdout == python.stdout.replace(str(again), str(recording))
    assert recording.read_text() == again.read_text()
    assert made.stderr == ""
    traces = [
        grl("run", "wall-follow", "--inputs", str(recording), *backend)
        for backend in ([], ["--backend", "c"])
    ]
    assert traces[0].returncode == traces[1].returncode == 0, traces[1].stderr
    assert traces[0].stdout.count("\n") == 201  # the header and 200 cycles
    assert traces[1].stdout == traces[0].stdout


def test_a_program_the_c_back_end_refuses_runs_on_python_said_once(tmp_path):
    program = tmp_path / "refused.grl"
    program.write_text(
        "(define (f x) (if (> x 1) (quote big) (quote small)))\n"
        "(define-input a 1.0)\n"
        "(define-signal s (f a))\n"
        "(define-output o s)\n"
    )
    done = grl("run", str(program), "--cycles", "2", "--backend", "c")
    assert done.returncode == 0
    assert done.stdout == "cycle,time,o\n0,0.0,small\n1,0.05,small\n"
    assert done.stderr == (
        f"the C back end cannot compile this program: {program}:3:1: a symbol: C holds "
        "booleans, integers, reals and vectors of them (big); it runs on Python\n"
    )


def test_the_repl_on_the_c_back_end_runs_native_and_falls_back_where_c_cannot():
    inputs = (
        "(define-input a 2.0)\n(define-signal b (* a 3))\n,step\nb\n"
        "(define (f x) (if (> x 1) (quote big) (quote small)))\n"
        "(define-signal s (f a))\n,step\ns\n"
        "(define-signal s (* a 10))\n,step\ns\n"
    )
    done = subprocess.run(
        [sys.executable, "-m", "grl", "repl", "--backend", "c"],
        input=inputs,
        capture_output=True,
        text=True,
        timeout=120,
        cwd=ROOT,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == [
        "cycle 1",
        "#{signal 14 b} = 6.0",
        "cycle 2",
        "#{signal 20 s} = big",  # a symbol: the program runs on Python
        "redefined s",
        "cycle 3",
        "#{signal 20 s} = 20.0",  # C again
    ]
    assert done.stderr == (
        "the C back end cannot compile this program: <repl-5>:1:1: a symbol: C holds "
        "booleans, integers, reals and vectors of them (small); it runs on Python\n"
    )


def test_a_vector_of_a_million_elements_runs_native():
    # its defaults are a loop in C, not a line an element (two million lines took gcc
    # minutes and gigabytes); a register's start that is not one value, a table
    program = (
        "(define-input scan (make-vector 1000000 3000.0))\n"
        "(define-input ids (make-vector 1000000 7))\n"
        "(define-signal total (vector-reduce + 0 ids))\n"
        "(define-register r (vector 1.0 2.0 3.0))\n"
        "(define-signal q (+ (vector-ref r 1) (vector-ref scan 999999)))\n"
    )
    py, c = both(program)
    assert native(c)
    for rt in (py, c):
        rt.step()
    assert c.value("total") == py.value("total") == 7_000_000
    assert c.value("q") == py.value("q") == 3002.0


GUARDS = """
(define-input sonar (vector 100.0 200.0 300.0))
(define-input i 7)
(define-input near #f)
(define-signal x (if (< i 3) (vector-ref sonar i) 0.0))
(define-signal y (if (> i 0) (/ 10.0 i) 0.0))
(define-signal deep (if (>= i 0) (if (< i 3) (sqrt (- (vector-ref sonar i) 150.0)) -1.0) 0.0))
(define-signal turn (if near (rt-vector (* 0.001 (vector-ref sonar i)) 0.0) (rt-vector 0.0 300.0)))
"""


def test_what_an_if_does_not_take_is_not_computed_a_guard_holds():
    # C computed both arms' values before choosing: the guard's own arm failed the cycle
    # (vector-ref index 7 of 3) where Python's, computing only the arm it takes, did not
    py, c = both(GUARDS)
    assert native(c)
    for i, near in ((7, False), (1, True), (3, False), (2, True)):
        for rt in (py, c):
            rt.set_input("i", i)
            rt.set_input("near", near)
            rt.step()
        for name in ("x", "y", "deep", "turn"):
            assert same(c.value(name), py.value(name)), (i, near, name)
    for rt in (py, c):  # the arm taken fails, on both
        rt.set_input("i", 5)
        rt.set_input("near", True)
    errors = []
    for rt in (py, c):
        with pytest.raises(RunError) as e:
            rt.step()
        errors.append(e.value.format())
    assert errors[0] == errors[1] and "vector-ref: index 5" in errors[0]


def test_an_empty_region_runs_on_python_and_a_computed_length_is_checked_each_cycle():
    with pytest.warns(FallbackWarning, match="a vector of no elements"):
        py, c = both(
            "(define-input v (vector 1.0 2.0 3.0))\n(define-signal r (vector-region-circular v 2 0))"
        )
    assert not native(c)
    py, c = both(
        "(define-input v (vector 5 2 7))\n(define-input k 2)\n(define-input i 0)\n"
        "(define-signal m (vector-min-region v i k))"
    )
    assert native(c)
    for inputs in ({"k": 4}, {"k": 0}, {"k": 1, "i": 3}, {"k": 2, "i": 1}):
        errors = []
        for rt in (py, c):
            for name, value in inputs.items():
                rt.set_input(name, value)
            try:
                rt.step()
                errors.append(rt.value("m"))
            except RunError as e:
                errors.append(e.format())
        assert errors[0] == errors[1], inputs
    assert errors[1] == 2  # the last: elements 1 and 2 of #(5 2 7)


def test_an_integer_beyond_64_bits_fails_the_native_cycle_where_python_grows():
    # C's signed overflow is undefined (wraps at best): the cycle fails instead, named
    program = (
        "(define-input a 9223372036854775000)\n(define-input b 1000)\n"
        "(define-signal s (+ a b))\n(define-signal m (* (- a) 2))\n"
        "(define-input v (vector 9223372036854775807 1))\n(define-signal r (vector-reduce + 0 v))\n"
    )
    py, c = both(program)
    assert native(c)
    py.step()
    assert py.value("s") == 9223372036854775000 + 1000  # Python's integers grow
    with pytest.raises(RunError) as e:
        c.step()
    assert e.value.format().splitlines()[0] == (
        "prog.grl:3:1: run-time error: cycle 0: computing s failed: "
        "+: an integer beyond the 64 bits C holds"
    )
    for rt in (py, c):  # within 64 bits: the same numbers
        rt.set_input("a", -5)
        rt.set_input("v", np.array([2**62, 2**62 - 1]))
        rt.step()
    assert [c.value(n) for n in "smr"] == [py.value(n) for n in "smr"] == [995, 10, 2**63 - 1]
    c.set_input("v", np.array([2**62, 2**62]))
    with pytest.raises(RunError, match="computing r failed: vector-reduce: an integer beyond"):
        c.step()


def test_the_least_64_bit_integer_divided_by_minus_one():
    # INT64_MIN / -1 overflows in C (a trap on x86): quotient fails the cycle, remainder and
    # modulo are 0, / is the real 2^63; the constant itself is written so that C takes it
    py, c = both(
        "(define-input a -9223372036854775808)\n(define-input b -1)\n"
        "(define-signal r (remainder a b))\n(define-signal m (modulo a b))\n"
        "(define-signal d (/ a b))\n"
    )
    assert native(c)
    for rt in (py, c):
        rt.step()
    assert [c.value(n) for n in "rmd"] == [0, 0, 2.0**63] == [py.value(n) for n in "rmd"]
    py, c = both("(define-input a -9223372036854775808)\n(define-input b -1)\n"
                 "(define-signal q (quotient a b))\n")  # fmt: skip
    py.step()
    assert py.value("q") == 2**63
    with pytest.raises(RunError, match="computing q failed: quotient: an integer beyond the 64"):
        c.step()


def test_an_overrun_on_the_native_step_names_the_signal_that_cost_most():
    # native code has no lines to time: the culprit is found on its Python twin (the same
    # program, state and inputs), and the message says so
    c = Runtime(backend="c")
    c.eval(
        "(define-input big (make-vector 1000000 1.0))\n(define-input front 3000.0)\n"
        "(define-signal near (< front 500))\n(define-signal bs (vector-reduce + 0 big))\n",
        "heavy.grl",
    )
    assert native(c)
    told: list = []
    c.on_overrun(told.append)
    c.run(cycles=5, hz=5000)
    assert len(told) == 1
    assert re.fullmatch(
        r"cycle \d+ took [\d.]+ ms at 5000 Hz: most of it in bs \(timed on the Python back end\)",
        str(told[0]),
    ), str(told[0])
    assert c.value("bs") == 1e6  # the native cycles committed as they ran


def test_an_overrun_whose_time_went_elsewhere_says_so_on_the_native_step():
    c = Runtime(backend="c")
    c.eval("(define-input x 1.0)\n(define-output y (* x 2.0))\n", "light.grl")
    assert native(c)
    told: list = []
    c.on_overrun(told.append)
    c.on_output("y", lambda v: time.sleep(0.03))  # the host's callback takes the time
    c.run(cycles=3, hz=100)
    assert told and "within the period: the time went elsewhere" in str(told[0]), told
