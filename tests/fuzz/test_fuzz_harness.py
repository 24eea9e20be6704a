"""The fuzz suite's own machinery: the seeds load, the mutations are deterministic and
do what they say, and the watchdog tells each outcome apart (a result it could not
tell would let a hang or an escape through as a pass)."""

from __future__ import annotations

import random

import pytest
from fuzz_mutations import EXTREME_NUMBERS, mutate, mutate_once, names, render, seeds, tokenize
from fuzz_reduce import PROFILES, make_cases, reduce, signature

from grl import Runtime

SEEDS = seeds()


@pytest.mark.parametrize("source", sorted(SEEDS))
def test_every_seed_reads_back_from_its_tokens_and_runs(source):
    text = SEEDS[source]
    assert render(*tokenize(text)) == text
    rt = Runtime(dt=0.01)
    rt.eval(text, source)
    rt.step(60)
    assert rt.cycle == 60


def test_includes_are_spliced_into_the_seed():
    assert "(include" not in SEEDS["examples/patrol.grl"]
    assert "(define-action (go-to" in SEEDS["examples/patrol.grl"]


def test_the_same_seed_gives_the_same_cases_and_another_seed_others():
    first, again = make_cases("eval", PROFILES["ci"], "7"), make_cases("eval", PROFILES["ci"], "7")
    other = make_cases("eval", PROFILES["ci"], "8")
    assert [c["text"] for c in first] == [c["text"] for c in again]
    assert sum(a["text"] != b["text"] for a, b in zip(first, other)) > len(first) // 2


def test_the_redefine_mode_leaves_out_seeds_that_run_scheme_in_their_cycles():
    sources = {c["source"] for c in make_cases("redefine", PROFILES["ci"], "7")}
    assert "tests/fuzz/seeds/compile-time.grl" not in sources
    assert "examples/patrol.grl" in sources


def test_mutations_change_the_program_the_way_they_say():
    pool = names()
    assert {"vector-region-circular", "behavior-or", "define-plan", "+", "sleep"} <= set(pool)
    tokens, trailing = tokenize(SEEDS["examples/wander.grl"])
    seen = set()
    for i in range(300):
        new, what = mutate_once(random.Random(i), tokens, pool)
        seen.add(what.split()[0])
        if what.startswith("number"):
            assert what.split(" -> ")[1].split()[0] in EXTREME_NUMBERS
            assert what.split(" -> ")[1].split()[0] in render(new)
        if what.startswith("identifier"):
            assert what.split(" -> ")[1].split()[0] in {t.text for t in new}
        assert render(new, trailing) != render(tokens, trailing) or what.startswith(
            ("identifier", "swap", "number")
        )  # a name replaced by itself
    assert seen >= {"delete", "insert", "swap", "number", "identifier", "drop", "add", "replace"}
    text, done = mutate(SEEDS["examples/wander.grl"], random.Random(1), pool, most=3)
    assert 1 <= len(done) <= 3 and text != SEEDS["examples/wander.grl"]


def case(mode, text, **more):
    return {
        "mode": mode,
        "text": text,
        "source": "examples/wander.grl",
        "cycles": 20,
        "soft": 1.0,
        "hard": 30.0,
        "seed": "t",
        "id": text[:20],
        **more,
    }


LIFTED_COUNTER = """
(define-input x 1.0)
(define calls 0)
(define (flaky x) (set! calls (+ calls 1)) (if (= calls 3) (car '()) x))
(define-signal y ((lift flaky) x))
"""


@pytest.mark.parametrize(
    "given, status, more",
    [
        (case("eval", SEEDS["examples/wander.grl"]), "ok", {}),
        (case("eval", "(define-signal a (+ 1 b"), "rejected", {}),
        (case("eval", SEEDS["examples/wander.grl"], load=True), "ok", {}),
        # the host feeds odd input values now and then: here -1, an index out of range
        (
            case("eval", "(define-input x 0)\n(define-signal y (vector-ref (vector 1 2) x))"),
            "run-error",
            {},
        ),
        (
            case(
                "eval", "(define-input x 1.0)\n(define-signal y (vector-ref (vector 1 2) (* x 9)))"
            ),
            "run-error",
            {},
        ),
        (case("eval", "(exit 3)"), "exit", {"code": 3}),
        (case("check", "(define-signal a 1)\n(exit 3)"), "exit", {"code": 3}),
        (
            case(
                "eval",
                "(define-input x 0)\n(define (f v) (if (> v 0) (exit 7) v))\n"
                "(define-signal y ((lift f) (+ x 1)))",
            ),
            "exit",
            {"code": 7, "phase": "step"},
        ),
        # the runtime reports an exit as ProgramExit: the Scheme layer's bare signal is not
        (
            case("exec", "from grl.scheme import SchemeExit\nraise SchemeExit(2)"),
            "escape",
            {"type": "SchemeExit"},
        ),
        (case("eval", "(let loop () (loop))"), "timeout", {"where": "scheme"}),
        (case("check", "(let loop () (loop))"), "timeout", {"where": "scheme"}),
        (case("check", "(define-signal a 1)"), "ok", {}),
        (case("check", "(define-signal a (+ 1 b))"), "rejected", {}),
        (
            case(
                "redefine",
                "(define-signal front 1)\n(define-signal x (+ y 1))",
                original=SEEDS["examples/wander.grl"],
            ),
            "rejected",
            {},
        ),
        (
            case("redefine", "(define-signal front 1)", original=SEEDS["examples/wander.grl"]),
            "ok",
            {},
        ),
        # the detectors themselves: a lifted procedure with a side effect makes a failed
        # cycle succeed when it is retried, which is what a half-committed cycle looks like
        (case("eval", LIFTED_COUNTER), "violation", {"phase": "step"}),
        (
            case(
                "redefine",
                "(set! calls 2)\n(define-signal z (+ nowhere 1))",
                cycles=40,
                original=LIFTED_COUNTER.replace("(= calls 3)", "(= calls 30)"),
            ),
            "violation",
            {"phase": "step"},
        ),
        (
            case("exec", "raise ValueError('boom')"),
            "escape",
            {"type": "ValueError", "signature": "ValueError from <string> in <module>"},
        ),
        (case("exec", "while True: pass"), "hang", {"where": "exec"}),
        (
            case(
                "exec",
                "import signal, time\nsignal.pthread_sigmask(signal.SIG_BLOCK, "
                "[signal.SIGPROF])\ntime.sleep(60)",
                hard=2.0,
            ),
            "hang",
            {"where": "killed"},
        ),
        (
            case(
                "exec",
                "import signal\nsignal.pthread_sigmask(signal.SIG_BLOCK, [signal.SIGPROF])\n"
                "while True: pass",
            ),
            "hang",
            {"where": "killed"},
        ),  # the CPU limit
        (
            case("exec", "import os, signal\nos.kill(os.getpid(), signal.SIGSEGV)"),
            "crash",
            {"detail": "died of SIGSEGV"},
        ),
    ],
    ids=lambda x: x.get("text", "")[:30].replace("\n", " ") if isinstance(x, dict) else None,
)
def test_the_watchdog_tells_the_outcomes_apart(pool, given, status, more):
    [result] = pool.run([given])
    assert result["status"] == status, result
    for key, value in more.items():
        assert result[key] == value, result


def test_a_batch_goes_on_after_a_case_that_kills_its_process(pool):
    crash = case("exec", "import os, signal\nos.kill(os.getpid(), signal.SIGKILL)")
    good = case("eval", "(define-signal a 1)")
    results = pool.run([good, crash, good, crash, good], batch=5)
    assert [r["status"] for r in results] == ["ok", "crash", "ok", "crash", "ok"]


def test_a_located_error_is_recorded_as_located(pool):
    evaluated, loaded = pool.run(
        [
            case("eval", "\n(define-signal a (+ 1 b))"),
            case("eval", "\n(define-signal a (+ 1 b))", load=True),
        ]
    )
    assert evaluated["error"]["located"] and evaluated["error"]["first_line"].startswith(
        "examples/wander.grl:2:"
    )
    assert loaded["error"]["located"] and loaded["error"]["first_line"].split(":")[0].endswith(
        "wander.grl"
    )


def test_a_failure_is_reduced_to_the_forms_that_still_fail(pool):
    noise = "(define-signal noise-a 1)\n(define-input noise-b 2.0)\n(define (noise-c x) x)\n"
    given = case("eval", noise + LIFTED_COUNTER + "(define-signal noise-d (+ noise-a 1))\n")
    [result] = pool.run([given])
    assert result["status"] == "violation"
    small = reduce(pool, given, signature(result), seconds=30)
    assert "noise" not in small and "(lift flaky)" in small
    [again] = pool.run([{**given, "text": small}])
    assert signature(again) == signature(result)


def test_a_frame_is_grls_by_where_its_file_is_not_by_a_folder_named_grl():
    from fuzz_cases import _short

    import grl.runtime.runtime

    assert _short(grl.runtime.runtime.__file__) == "grl/runtime/runtime.py"
    assert _short(__file__) == "tests/fuzz/test_fuzz_harness.py"
    elsewhere = "/src/grl/tests/fuzz/fuzz_cases.py"  # another checkout, in a folder named grl
    assert _short(elsewhere) == elsewhere
    assert _short("<string>") == "<string>"


@pytest.mark.slow
def test_an_escape_is_told_apart_in_a_checkout_named_grl(tmp_path):
    # the harness itself run from a folder named grl: its own frames are not grl's, so the
    # escape's signature is the code that raised, as in any other checkout
    import json
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    here = tmp_path / "grl" / "tests" / "fuzz"
    here.mkdir(parents=True)
    shutil.copy(Path(__file__).with_name("fuzz_cases.py"), here)
    script = (
        "import json, sys\n"
        f"sys.path.insert(0, {str(here)!r})\n"
        "import fuzz_cases\n"
        f"r = fuzz_cases.run_case({case('exec', 'raise ValueError(1)')!r}, lambda p: None)\n"
        "sys.__stdout__.write(json.dumps(r))\n"
    )
    r = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120, cwd=here
    )
    assert r.returncode == 0, r.stderr
    result = json.loads(r.stdout)
    assert result["status"] == "escape", result
    assert result["signature"] == "ValueError from <string> in <module>", result
