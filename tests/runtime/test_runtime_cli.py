"""SPEC §10: `grl run FILE --cycles N [--dt S] [--trace a,b]` prints a CSV trace in
Scheme syntax; `grl check FILE` links a program and reports errors with file:line:col."""

from __future__ import annotations

import pytest


def rows(out: str) -> list[list[str]]:
    return [line.split(",") for line in out.splitlines()]


STATE = """
(define-signal i (integrator 1 0.0))
(define-signal p (previous cycle -1))
(define-signal gate (case cycle ((2 3) #t) (else #f)))
(define-signal l (latch (* 1 cycle) gate 99))
(define-signal b (case cycle ((0 1 4) #t) (else #f)))
(define-signal r (rising-edge b))
(define-signal f (falling-edge b))
(define-signal tg (toggle b #f))
(define-signal tt (true-time b))
(define-signal c cycle)
"""


def test_run_traces_every_state_element_cycle_by_cycle(grl_cli, tmp_path):
    src = tmp_path / "state.grl"
    src.write_text(STATE)
    r = grl_cli(
        "run", str(src), "--cycles", "6", "--dt", "0.01", "--trace", "i,p,gate,l,b,r,f,tg,tt,c,dt"
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == [
        "cycle,time,i,p,gate,l,b,r,f,tg,tt,c,dt",
        "0,0.0,0.0,-1,#f,99,#t,#t,#f,#t,0.0,0,0.01",
        "1,0.01,0.01,0,#f,99,#t,#f,#f,#t,0.01,1,0.01",
        "2,0.02,0.02,1,#t,2,#f,#f,#t,#t,0.0,2,0.01",
        "3,0.03,0.03,2,#t,3,#f,#f,#f,#t,0.0,3,0.01",
        "4,0.04,0.04,3,#f,3,#t,#t,#f,#f,0.0,4,0.01",
        "5,0.05,0.05,4,#f,3,#f,#f,#t,#f,0.0,5,0.01",
    ]


def test_run_writes_floats_the_scheme_way(grl_cli, tmp_path):
    # the trace uses Scheme's printer: shortest round-trip digits, an exponent without
    # + or leading zeros (Python would write 1.5e-07 and 1e+21)
    src = tmp_path / "floats.grl"
    src.write_text("(define-signal tiny 1.5e-7)\n(define-signal big (* 1e21 (+ cycle 1)))\n")
    r = grl_cli("run", str(src), "--cycles", "2", "--trace", "tiny,big")
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == [
        "cycle,time,tiny,big",
        "0,0.0,1.5e-7,1.0e21",
        "1,0.05,1.5e-7,2.0e21",
    ]


def test_run_integrator_values_stay_exact(grl_cli, tmp_path):
    src = tmp_path / "i.grl"
    src.write_text("(define-signal i (integrator 1 0.0))\n")
    r = grl_cli("run", str(src), "--cycles", "100", "--dt", "0.01", "--trace", "i")
    assert r.returncode == 0, r.stderr
    got = [row[2] for row in rows(r.stdout)[1:]]
    assert got == [repr(k * 0.01) for k in range(100)]
    assert got[:8] == ["0.0", "0.01", "0.02", "0.03", "0.04", "0.05", "0.06", "0.07"]


def test_run_writes_values_in_scheme_syntax(grl_cli, tmp_path):
    src = tmp_path / "values.grl"
    src.write_text("""
(define-input sonar (vector 3.0 1.0 2.0))
(define-signal v (vector cycle 2))
(define-signal close (< sonar 2.5))
(define-signal n 3)
(define-signal half 0.5)
(define-signal s 'fast)
(define-output base (motor-vector (behavior #t (rt-vector 0.8 0.0))))
""")
    r = grl_cli("run", str(src), "--cycles", "2", "--trace", "v,close,n,half,s,base")
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == [
        "cycle,time,v,close,n,half,s,base",
        "0,0.0,#(0 2),#(#f #t #t),3,0.5,fast,(rt-vector 0.8 0.0)",
        "1,0.05,#(1 2),#(#f #t #t),3,0.5,fast,(rt-vector 0.8 0.0)",
    ]


def test_run_without_trace_prints_the_outputs(grl_cli, tmp_path):
    src = tmp_path / "out.grl"
    src.write_text("(define-signal hidden 1)\n(define-output base (rt-vector 0.8 0.0))\n")
    r = grl_cli("run", str(src), "--cycles", "1")
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == ["cycle,time,base", "0,0.0,(rt-vector 0.8 0.0)"]


def test_run_with_dt(grl_cli, tmp_path):
    src = tmp_path / "dt.grl"
    src.write_text("(define-signal i (integrator 2 1.0))\n")
    r = grl_cli("run", str(src), "--cycles", "3", "--dt", "0.5", "--trace", "i")
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == ["cycle,time,i", "0,0.0,1.0", "1,0.5,2.0", "2,1.0,3.0"]


def test_run_default_dt_is_the_other_hosts_one(grl_cli, tmp_path):
    # grl run steps as grl sim, the REPL (20 Hz) and the bridge do: 0.05 s a cycle
    src = tmp_path / "clock.grl"
    src.write_text("(define-signal i (integrator 1 0.0))\n")
    r = grl_cli("run", str(src), "--cycles", "3", "--trace", "dt,i")
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == [
        "cycle,time,dt,i",
        "0,0.0,0.05,0.0",
        "1,0.05,0.05,0.05",
        "2,0.1,0.05,0.1",
    ]
    from grl.cli import parser

    sim = parser().parse_args(["sim", str(src)])
    assert sim.dt == 0.05


def test_run_reports_a_failing_cycle_with_its_location(grl_cli, tmp_path):
    src = tmp_path / "fail.grl"
    src.write_text("\n(define (f x) (if (> x 1) (car x) x))\n(define-signal y ((lift f) cycle))\n")
    r = grl_cli("run", str(src), "--cycles", "5", "--trace", "y")
    assert r.returncode == 1
    assert r.stdout.splitlines() == ["cycle,time,y", "0,0.0,0", "1,0.05,1"]
    assert r.stderr.startswith(f"{src}:3:1: run-time error: cycle 2")
    assert r.stderr.count("run-time error") == 1  # not logging's own copy of it as well
    assert "Traceback" not in r.stderr


def test_check_a_good_program(grl_cli, tmp_path):
    src = tmp_path / "good.grl"
    src.write_text("(define-signal n)\n(define-signal n (previous (+ n 1) 0))\n")
    r = grl_cli("check", str(src))
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(f"{src}: ok")


@pytest.mark.parametrize(
    ("text", "where", "words"),
    [
        (
            "\n(define-signal a)\n(define-signal b (+ a 1))\n(define-signal a (* b 2))\n",
            "4:1",
            ["combinational loop", "a", "b"],
        ),
        ("\n\n(define-signal x)\n", "3:1", ["x is declared but never defined"]),
        ("\n(define-input f #f)\n(define-signal x (+ f 1))\n", "3:1", ["type clash"]),
    ],
)
def test_check_reports_a_link_error_with_file_line_col(grl_cli, tmp_path, text, where, words):
    src = tmp_path / "bad.grl"
    src.write_text(text)
    r = grl_cli("check", str(src))
    assert r.returncode == 1
    first = r.stderr.splitlines()[0]
    assert first.startswith(f"{src}:{where}: link error:")
    for w in words:
        assert w in first
    assert "Traceback" not in r.stderr


def test_run_refuses_to_trace_an_unknown_name(grl_cli, tmp_path):
    src = tmp_path / "x.grl"
    src.write_text("(define-signal x 1)\n")
    r = grl_cli("run", str(src), "--cycles", "2", "--trace", "x,nope")
    assert r.returncode == 1
    assert "nope" in r.stderr and "Traceback" not in r.stderr
