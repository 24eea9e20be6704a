"""The C back end as a user meets it: `grl compile FILE --target c -o DIR`, the C compiled
with the strict flags the docs give, and its harness replaying a recording, whose trace
must be the one `grl run FILE --inputs REC.csv` prints, character for character (the same
IEEE operations in the same order give the same numbers, printed the same way).

Compiling C starts processes (gcc), so the module is in the slow tier."""

from __future__ import annotations

import os
import random
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from grl import Runtime
from grl.backends.c import Refused, compile_program

pytestmark = pytest.mark.slow

CC = shutil.which("cc") or shutil.which("gcc")
STRICT = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic"]
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
RUNNABLE = [
    p.stem
    for p in sorted(EXAMPLES.glob("*.grl"))
    if not p.name.endswith(".test.grl") and p.stem != "go-to"  # go-to: a library
]

if CC is None:  # CI has gcc; a machine without a C compiler cannot run these
    pytest.skip("no C compiler (cc or gcc) on PATH", allow_module_level=True)


def build(grl_cli, program: Path, out: Path, *extra: str, cc: str | None = CC) -> Path:
    """`grl compile` then cc: the harness executable."""
    r = grl_cli("compile", program, "--target", "c", "-o", out, *extra)
    assert r.returncode == 0, r.stderr
    exe = out / "harness"
    assert cc is not None
    cc = subprocess.run(
        [cc, *STRICT, *sorted(str(p) for p in out.glob("*.c")), "-lm", "-o", str(exe)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert cc.returncode == 0, cc.stderr  # type: ignore[union-attr]
    return exe


def harness_trace(exe: Path, recording: Path) -> subprocess.CompletedProcess:
    with open(recording, encoding="utf-8") as f:
        return subprocess.run([str(exe)], stdin=f, capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize("name", RUNNABLE)
def test_every_bundled_example_gives_grl_runs_trace(grl_cli, tmp_path, name):
    program = EXAMPLES / f"{name}.grl"
    rec = tmp_path / "rec.csv"
    r = grl_cli("sim", program, "--seconds", "20", "--record", rec)
    assert r.returncode == 0, r.stderr
    exe = build(grl_cli, program, tmp_path / "build")
    c = harness_trace(exe, rec)
    assert c.returncode == 0, c.stderr
    py = grl_cli("run", program, "--inputs", rec)
    assert py.returncode == 0, py.stderr
    assert len(c.stdout.splitlines()) == 401  # the header and 400 cycles
    assert c.stdout == py.stdout


@pytest.mark.parametrize("name", ["graded", "fetch"])
def test_a_step_function_in_parts_gives_the_same_trace(grl_cli, tmp_path, monkeypatch, name):
    # a large program's step is cut into functions (large.py); small limits cut these too
    import grl.backends.c.large as large

    monkeypatch.setattr(large, "LINES", 10)
    monkeypatch.setattr(large, "PART", 15)
    program = EXAMPLES / f"{name}.grl"
    rec = tmp_path / "rec.csv"
    assert grl_cli("sim", program, "--seconds", "10", "--record", rec).returncode == 0
    exe = build(grl_cli, program, tmp_path / "build")
    assert "_part3(" in (tmp_path / "build" / f"{name}.c").read_text()
    c = harness_trace(exe, rec)
    py = grl_cli("run", program, "--inputs", rec)
    assert c.returncode == 0, c.stderr
    assert c.stdout == py.stdout


COMPILERS = [c for c in ("gcc", "clang") if shutil.which(c)]


@pytest.mark.parametrize("cc", COMPILERS)
def test_every_example_compiles_warning_free_under_each_compiler(grl_cli, tmp_path, cc):
    for name in [*RUNNABLE, "go-to"]:
        build(grl_cli, EXAMPLES / f"{name}.grl", tmp_path / name, cc=cc)
    for name in ("fetch", "graded"):  # plans, arbitration, vectors in single precision
        build(grl_cli, EXAMPLES / f"{name}.grl", tmp_path / f"{name}-f", "--float", cc=cc)


PLANS = """
(define-input x 0.0)
(define-input go #f)
(define-register count 0)
(define-register total 0.0)
(define-register phase 0)
(define-action (push (level 0.0))
  (trigger-when (> x 5.0))
  (terminate-when (> x level))
  (rt-vector 0.5 level))
(define-plan (first)               ; defined before the plan it calls: deferred writes
  (while #t
    (second 2)
    (if (> x 1.0) (set! phase 1) (set! phase 2))
    (when go (push 3.0))
    (wait (or go (> x 2.0)))
    (sleep 50)))
(define-plan (second n)
  (let* ((a n) (b (* a 2)))
    (set! count (+ count b))
    (set! total (+ total x))
    (sleep 100)))
(define-plan (third)
  (start (second 5))
  (wait-action push)
  (stop second)
  (set! phase 9))
(start (first))
(start (third))
(define-output c count)
(define-output t total)
(define-output ph phase)
(define-output m (motor-vector (behavior-or push (behavior #t (rt-vector 0.0 0.0)))))
(define-output busy (running? second))
"""


def test_actions_and_plans_cycle_for_cycle(grl_cli, tmp_path):
    program = tmp_path / "plans.grl"
    program.write_text(PLANS)
    rows = ["cycle,time,x,go"]
    for k in range(400):
        x = round(random.Random(k).uniform(-1, 7), 3)
        rows.append(f"{k},{round(k * 0.05, 9)!r},{x!r},{'#t' if (k // 13) % 3 == 0 else '#f'}")
    rec = tmp_path / "rec.csv"
    rec.write_text("\n".join(rows) + "\n", encoding="utf-8")
    c = harness_trace(build(grl_cli, program, tmp_path / "build"), rec)
    py = grl_cli("run", program, "--inputs", rec)
    assert py.returncode == 0, py.stderr
    assert c.returncode == 0, c.stderr
    assert c.stdout == py.stdout
    phases = {line.split(",")[4] for line in py.stdout.splitlines()[1:]}
    assert {"1", "2", "9"} <= phases  # every branch ran


ELEMENTS = """
(define-input x 0.0)
(define-input n 0)
(define-input on #f)
(define-input v (make-vector 4 0.0))
(define-signal p (previous x 1.5))
(define-signal i (integrator x 0.25))
(define-signal l (latch x on 0.5))
(define-signal up (rising-edge on))
(define-signal down (falling-edge on))
(define-signal flip (toggle on #f))
(define-signal held (true-time on))
(define-signal q (quotient n 3))
(define-signal m (modulo n -4))
(define-signal r (remainder n -4))
(define-signal half (/ n 2))
(define-signal w (vector-ref v (modulo n 4)))
(define-signal big (vector-max v))
(define-signal small (vector-min (vector-region-circular v 3 3)))
(define-signal total (vector-reduce + 0 v))
(define-signal shifted (vector-map-test))
(define-output out (+ p i l (if up 1 0) (if down 2 0) (if flip 4 0) held q m r half w
                      big small total))
(define-output flags (vector (> x 1.0) (< x -1.0) on))
(define-output scaled (* v (clamp x -2 2)))
"""


def scripted(path: Path, cycles: int) -> None:
    """A recording of varied inputs: signs, zeros, edges, repeats."""
    rows = ["cycle,time,x,n,on,v"]
    for k in range(cycles):
        x = [0.0, 1.25, -3.5, 2.0, -0.0, 7.75, 1e-7, -2.5][k % 8] * (1 + k // 8)
        n = [0, 5, -7, 12, 3, -1][k % 6] + k
        on = "#t" if (k // 3) % 2 else "#f"
        v = " ".join(repr(float((k * 7 + j * 3) % 11) - 4.5) for j in range(4))
        rows.append(f"{k},{round(k * 0.05, 9)!r},{x!r},{n},{on},#({v})")
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")


def test_state_elements_integers_and_vectors_cycle_for_cycle(grl_cli, tmp_path):
    program = tmp_path / "elements.grl"
    program.write_text(ELEMENTS.replace("(define-signal shifted (vector-map-test))\n", ""))
    rec = tmp_path / "rec.csv"
    scripted(rec, 120)
    exe = build(grl_cli, program, tmp_path / "build")
    c = harness_trace(exe, rec)
    py = grl_cli("run", program, "--inputs", rec)
    assert py.returncode == 0, py.stderr
    assert c.returncode == 0, c.stderr
    assert c.stdout == py.stdout


def test_arg_max_and_min_pick_the_first_as_numpy_does(grl_cli, tmp_path):
    program = tmp_path / "arg.grl"
    program.write_text(
        "(define-input v (make-vector 5 0.0))\n(define-input b (make-vector 3 #f))\n"
        "(define-input w (vector 1 2 3))\n"
        "(define-output hi (vector-arg-max v))\n(define-output lo (vector-arg-min v))\n"
        "(define-output bh (vector-arg-max b))\n(define-output bl (vector-arg-min b))\n"
        "(define-output wh (vector-arg-max w))\n"
    )
    rec = tmp_path / "rec.csv"
    rec.write_text(
        "cycle,time,v,b,w\n0,0.0,#(1.0 3.0 3.0 -2.0 -2.0),#(#f #t #t),#(3 1 3)\n"
        "1,0.05,#(-0.0 0.0 0.0 -0.0 5.0),#(#t #t #f),#(0 5 -5)\n"
        "2,0.1,#(1.0 1.0 1.0 1.0 1.0),#(#f #f #f),#(1 1 1)\n",
        encoding="utf-8",
    )
    c = harness_trace(build(grl_cli, program, tmp_path / "build"), rec)
    py = grl_cli("run", program, "--inputs", rec)
    assert py.returncode == 0, py.stderr
    assert c.stdout == py.stdout
    assert c.stdout.splitlines()[1] == "0,0.0,1,3,1,0,0"


def test_a_failing_cycle_stops_the_harness_with_the_signals_location(grl_cli, tmp_path):
    program = tmp_path / "div.grl"
    program.write_text("(define-input n 1)\n(define-output q (quotient 10 n))\n")
    rec = tmp_path / "rec.csv"
    rec.write_text("cycle,time,n\n0,0.0,5\n1,0.05,0\n2,0.1,2\n", encoding="utf-8")
    exe = build(grl_cli, program, tmp_path / "build")
    c = harness_trace(exe, rec)
    assert c.returncode == 1
    assert c.stdout.splitlines() == ["cycle,time,q", "0,0.0,2"]
    assert c.stderr.strip() == (f"error: cycle 1: {program}:2:1: quotient: division by zero (in q)")


def test_error_texts_can_be_left_out_for_a_board_short_of_ram(grl_cli, tmp_path):
    # -DGRL_NO_ERROR_TEXTS: no text table (avr-gcc keeps constants in RAM); the cycle
    # still fails with its error's number, the same trace before it
    program = tmp_path / "div.grl"
    program.write_text("(define-input n 1)\n(define-output q (quotient 10 n))\n")
    rec = tmp_path / "rec.csv"
    rec.write_text("cycle,time,n\n0,0.0,5\n1,0.05,0\n2,0.1,2\n", encoding="utf-8")
    program_c(grl_cli, program, tmp_path / "build")
    exe = tmp_path / "build" / "harness"
    assert CC is not None
    done = subprocess.run(
        [CC, *STRICT, "-DGRL_NO_ERROR_TEXTS", *map(str, (tmp_path / "build").glob("*.c")),
         "-lm", "-o", str(exe)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    c = harness_trace(exe, rec)
    assert c.returncode == 1
    assert c.stdout.splitlines() == ["cycle,time,q", "0,0.0,2"]
    assert c.stderr.strip() == "error: cycle 1: error 1"
    assert "division by zero" not in exe.read_bytes().decode("latin-1")


@pytest.mark.parametrize(
    ("expr", "value", "message"),
    [
        ("(sqrt x)", "-4.0", "sqrt: the square root of a negative number is a complex number"),
        ("(log x)", "-1.0", "log: the logarithm of a negative number is a complex number"),
        ("(asin x)", "2.0", "asin: the arcsine of a number beyond -1 to 1 is a complex number"),
        ("(expt x 0.5)", "-8.0", "expt: a negative number to a fractional power is a complex"),
    ],
)
def test_a_complex_result_fails_the_cycle_as_in_python(grl_cli, tmp_path, expr, value, message):
    program = tmp_path / "c.grl"
    program.write_text(f"(define-input x 1.0)\n(define-output y {expr})\n")
    rec = tmp_path / "rec.csv"
    rec.write_text(f"cycle,time,x\n0,0.0,0.5\n1,0.05,{value}\n", encoding="utf-8")
    c = harness_trace(build(grl_cli, program, tmp_path / "build"), rec)
    assert c.returncode == 1
    assert len(c.stdout.splitlines()) == 2  # the header and cycle 0
    assert c.stderr.startswith(f"error: cycle 1: {program}:2:1: {message}"), c.stderr
    py = grl_cli("run", program, "--inputs", rec)
    assert py.returncode == 1 and "complex number" in py.stderr


def test_a_plan_writes_a_vector_into_a_register(grl_cli, tmp_path):
    program = tmp_path / "v.grl"
    program.write_text(
        "(define-input sonar (make-vector 4 1.0))\n"
        "(define-action (go (v (vector 0.0 0.0))) v)\n"
        "(define-output mv (motor-vector go))\n"
        "(define-plan (p) (let* ((v (vector-region sonar 1 2)) (w (* v 2))) (go w)))\n"
        "(start (p))\n"
    )
    rec = tmp_path / "rec.csv"
    rows = [f"{k},{round(k * 0.05, 9)!r},#(1.0 {k}.5 2.0 3.0)" for k in range(6)]
    rec.write_text("cycle,time,sonar\n" + "\n".join(rows) + "\n", encoding="utf-8")
    c = harness_trace(build(grl_cli, program, tmp_path / "build"), rec)
    py = grl_cli("run", program, "--inputs", rec)
    assert c.returncode == 0, c.stderr
    assert c.stdout == py.stdout
    assert "3,0.15,#(1.0 4.0)" in c.stdout  # the region bound in cycle 0, doubled


def program_c(grl_cli, program: Path, out: Path, *extra: str) -> Path:
    """`grl compile`: the program's own C file (not the harness)."""
    r = grl_cli("compile", program, "--target", "c", "-o", out, *extra)
    assert r.returncode == 0, r.stderr
    return next(p for p in out.glob("*.c") if not p.name.endswith("_harness.c"))


def compiles(cc: list[str], source: Path) -> None:
    done = subprocess.run(
        [*cc, "-c", str(source), "-o", os.devnull], capture_output=True, text=True
    )
    assert done.returncode == 0, f"{' '.join(cc)} {source.name}:\n{done.stderr}"


def test_float_mode_computes_in_float_only(grl_cli, tmp_path):
    """--float: no double arithmetic in the step (-Wdouble-promotion finds any float made
    double), the time and dt of the call made reals first."""
    assert CC is not None
    for name in [*RUNNABLE, "go-to"]:
        source = program_c(grl_cli, EXAMPLES / f"{name}.grl", tmp_path / name, "--float")
        compiles([CC, *STRICT, "-Wdouble-promotion"], source)


# Microcontroller toolchains, where this machine has them (Debian: gcc-arm-none-eabi with
# libnewlib-arm-none-eabi, gcc-avr with avr-libc); CI has neither
BOARDS = {
    "cortex-m4f": ["arm-none-eabi-gcc", "-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard",
                   "-mfpu=fpv4-sp-d16", "-Os", "-Wdouble-promotion"],
    "atmega328p": ["avr-gcc", "-mmcu=atmega328p", "-Os"],
}  # fmt: skip


@pytest.mark.parametrize("board", list(BOARDS))
def test_every_example_compiles_for_a_microcontroller(grl_cli, tmp_path, board):
    cc = BOARDS[board]
    if shutil.which(cc[0]) is None:
        pytest.skip(f"{cc[0]} is not installed (a cross compiler; CI has none)")
    for name in [*RUNNABLE, "go-to"]:
        source = program_c(grl_cli, EXAMPLES / f"{name}.grl", tmp_path / name, "--float")
        compiles([*cc, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"], source)


def test_float_mode_compiles_cleanly(grl_cli, tmp_path):
    build(grl_cli, EXAMPLES / "patrol.grl", tmp_path / "build", "--float")
    header = (tmp_path / "build" / "patrol.h").read_text()
    assert "typedef float grl_real;" in header


def test_names_are_c_identifiers_with_the_grl_name_beside(grl_cli, tmp_path):
    program = tmp_path / "names.grl"
    program.write_text(
        "(define-input blocked? #f)\n(define-input for 1.0)\n"
        "(define-output set-speed! (if blocked? 0.0 for))\n"
    )
    r = grl_cli("compile", program, "-o", tmp_path / "b")
    assert r.returncode == 0, r.stderr
    header = (tmp_path / "b" / "names.h").read_text()
    assert f"bool blocked_p;  /* blocked?  {program}:1:1 */" in header
    assert "grl_real for_;  /* for" in header
    assert "grl_real set_speed_x;  /* set-speed! */" in header
    source = (tmp_path / "b" / "names.c").read_text()
    assert f"/* set-speed!  {program}:3:1 */" in source


@pytest.mark.parametrize(
    ("text", "message", "where"),
    [
        (
            "(define-input x 0.0)\n(define-output s (if (> x 0) 'ahead 'behind))\n",
            "the C back end cannot compile a symbol",
            "2:",
        ),
        (
            "(define (f x) (* x 2))\n(define-input x 0.0)\n(define-output y ((lift f) x))\n",
            "the C back end cannot compile a Scheme procedure called at run time (y)",
            "3:1",
        ),
        (
            "(define-input x 0.0)\n(define-output y (if (> x 0) 1.0 #f))\n",
            "a number in some cycles and a boolean in others",
            "2:1",
        ),
        (
            "(define-register r 0)\n(define-plan (p) (scheme (display 1)) (set! r 1))\n"
            "(start (p))\n(define-output o r)\n",
            "cannot compile a (scheme ...) step of p: it runs Scheme at run time",
            "2:1",
        ),
        (
            "(define-input v (make-vector 3 1.0))\n"
            "(define-output o (vector-reduce (lambda (a b) (+ a b)) 0.0 v))\n",
            "(vector-reduce ...) of a procedure other than + * min max (o)",
            "2:1",
        ),
        (
            "(define-input x 1.5)\n(define-output o (exact x))\n",
            "(exact ...) of a real (its result may be a ratio) (o)",
            "2:1",
        ),
        (
            "(define-input x 1.5)\n(define-output o (quotient x 2))\n",
            "(quotient ...) of a real or a vector",
            "2:1",
        ),
        (
            "(define-input v (make-vector 3 1.0))\n"
            "(define-output o (integrator v (make-vector 3 0.0)))\n",
            "(integrator ...) of a vector (o)",
            "2:1",
        ),
    ],
)
def test_what_c_cannot_be_is_refused_with_its_location(grl_cli, tmp_path, text, message, where):
    program = tmp_path / "bad.grl"
    program.write_text(text)
    r = grl_cli("compile", program, "-o", tmp_path / "b")
    assert r.returncode == 1
    first = r.stderr.splitlines()[0]
    assert first.startswith(f"{program}:{where}"), first
    assert message in first, first
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "b").exists()  # nothing written


def test_a_register_written_reals_is_a_real():
    rt = Runtime()
    rt.eval(
        "(define-register r 0)\n(define-input x 0.5)\n"
        "(define-plan (p) (set! r x))\n(start (p))\n(define-output o r)\n"
    )
    program = compile_program(rt.step_function, "p")
    assert "grl_real r;" in program.header


def test_refusal_is_a_link_error_through_the_api():
    rt = Runtime()
    rt.eval("(define-input x 0.0)\n(define-output s (if (> x 0) 'a 'b))\n", "prog.grl")
    with pytest.raises(Refused) as e:
        compile_program(rt.step_function, "s")
    assert "symbol" in str(e.value)


def replay_main(rows: list[list[float]], avr: bool) -> str:
    """A board's main for the wall follower: the recorded sonar in a table, each cycle's
    base as the bits of its floats in hex (exact), on the UART (AVR) or stdout (host)."""
    table = ",\n".join("{" + ", ".join(f"{v!r}f" for v in row) + "}" for row in rows)
    avr_io = "#include <avr/io.h>\n#include <avr/pgmspace.h>\n#include <avr/sleep.h>\n"
    return f"""#include <stdint.h>
#include <string.h>
#include "wall_follow.h"
{avr_io + "#include <avr/interrupt.h>" if avr else "#include <stdio.h>"}
static const float SONAR[{len(rows)}][16] {"PROGMEM" if avr else ""} = {{
{table}
}};
static void put(char c) {{ {"while (!(UCSR0A & (1 << UDRE0))) {} UDR0 = c;" if avr else "putchar(c);"} }}
static void hex(float f) {{
    uint32_t b;
    memcpy(&b, &f, 4);
    for (int i = 7; i >= 0; i--) put("0123456789abcdef"[(b >> (4 * i)) & 15]);
}}
int main(void) {{
    static wall_follow_state st;
    static wall_follow_inputs in;
    static wall_follow_outputs out;
    {"UBRR0H = 0; UBRR0L = 8; UCSR0B = (1 << TXEN0); UCSR0C = (3 << UCSZ00);" if avr else ""}
    wall_follow_init(&st);
    wall_follow_default_inputs(&in);
    for (int k = 0; k < {len(rows)}; k++) {{
        for (int i = 0; i < 16; i++)
            in.sonar[i] = {"pgm_read_float(&SONAR[k][i])" if avr else "SONAR[k][i]"};
        put(wall_follow_step(&st, &in, &out, (float)k * 0.05f, 0.05f) ? 'E' : ' ');
        hex(out.base.rotation);
        put(' ');
        hex(out.base.translation);
        put('\\n');
    }}
    {"cli(); sleep_mode();" if avr else ""}
    return 0;
}}
"""


def test_the_wall_follower_on_a_simulated_atmega328p_gives_the_pcs_floats(grl_cli, tmp_path):
    """The --float C on an 8-bit AVR (simavr running avr-gcc's build) against the same C
    on this machine, fed 200 cycles the simulator recorded in the cluttered world: the
    same bits in every output of every cycle."""
    missing = [t for t in ("avr-gcc", "simavr") if shutil.which(t) is None]
    if missing:
        pytest.skip(f"{' and '.join(missing)} not installed (CI has neither)")
    recording = tmp_path / "rec.csv"
    r = grl_cli("sim", "wall-follow", "--world", "cluttered", "--seconds", "10",
                "--record", recording)  # fmt: skip
    assert r.returncode == 0, r.stderr
    lines = recording.read_text().splitlines()[1:]
    rows = [[float(x) for x in line.split(",", 2)[2].strip("#()").split()] for line in lines]
    source = program_c(grl_cli, EXAMPLES / "wall-follow.grl", tmp_path / "wf", "--float")
    for board, avr in (("avr", True), ("pc", False)):
        (tmp_path / f"{board}.c").write_text(replay_main(rows, avr))
    elf, pc = tmp_path / "replay.elf", tmp_path / "replay"
    for cc, out in ((["avr-gcc", "-mmcu=atmega328p", "-Os"], elf), ([CC, "-O2"], pc)):
        board = "avr" if out == elf else "pc"
        built = subprocess.run(
            [*cc, "-std=c99", "-ffp-contract=off", f"-I{source.parent}", str(source),
             str(tmp_path / f"{board}.c"), "-lm", "-o", str(out)],
            capture_output=True, text=True, timeout=120,
        )  # fmt: skip
        assert built.returncode == 0, built.stderr
    on_pc = subprocess.run([str(pc)], capture_output=True, text=True, timeout=60).stdout
    ran = subprocess.run(
        ["simavr", "-m", "atmega328p", "-f", "16000000", str(elf)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    # simavr shows the UART's output coloured, each newline as "." and a newline
    uart = re.sub(r"\x1b\[[0-9;]*m", "", ran.stdout + ran.stderr)
    on_avr = [
        line[:-1]
        for line in uart.splitlines()
        if re.fullmatch(r"[ E][0-9a-f]{8} [0-9a-f]{8}\.", line)
    ]
    assert len(on_pc.splitlines()) == 200 and len(set(on_pc.splitlines())) > 50
    assert on_avr == on_pc.splitlines()


def test_names_that_would_end_a_c_comment_are_written_safely(grl_cli, tmp_path):
    # `a*/b` is a GRL identifier; in a C comment it ended the comment (the C did not build)
    program = tmp_path / "names.grl"
    program.write_text(
        "(define-input x 0.0)\n(define-signal a*/b (+ x 1))\n(define-signal c/*d (* a*/b 2))\n"
        "(define-register n*/ 0)\n(define-plan (p*/q) (while #t (set! n*/ (+ n*/ 1)) (sleep 10)))\n"
        "(start (p*/q))\n(define-output o c/*d)\n(define-output m n*/)\n"
    )
    rec = tmp_path / "rec.csv"
    rec.write_text("cycle,time,x\n" + "".join(f"{k},{k * 0.05!r},{k * 0.5!r}\n" for k in range(30)))
    exe = build(grl_cli, program, tmp_path / "build")  # strict, -Werror: -Wcomment too
    c = harness_trace(exe, rec)
    py = grl_cli("run", program, "--inputs", rec)
    assert py.returncode == 0, py.stderr
    assert c.returncode == 0, c.stderr
    assert c.stdout == py.stdout
    assert "/* a* /b  " in (tmp_path / "build" / "names.c").read_text()


def test_eight_plans_fit_an_atmega328p_without_their_error_texts(grl_cli, tmp_path):
    # avr-gcc keeps every constant in RAM: 8 counting plans' error texts alone do not
    # leave room in the ATmega328P's 2 KB; without them the program links
    if shutil.which("avr-gcc") is None:
        pytest.skip("avr-gcc is not installed (a cross compiler; CI has none)")
    program = tmp_path / "eight.grl"
    program.write_text(
        "".join(
            f"(define-register n{i} 0)\n"
            f"(define-action (a{i} (until 0)) (terminate-when (>= cycle until)) (* until 2))\n"
            f"(define-plan (p{i}) (while (< n{i} 1000000) (a{i} (+ cycle {1 + i % 5}))"
            f" (sleep {10 * (1 + i % 7)}) (set! n{i} (+ n{i} 1))))\n(start (p{i}))\n"
            for i in range(8)
        )
    )
    source = program_c(grl_cli, program, tmp_path / "build", "--float")
    main = tmp_path / "main.c"
    main.write_text(
        '#include "eight.h"\n'
        "static eight_state st; static eight_inputs in; static eight_outputs out;\n"
        "int main(void) { eight_init(&st); eight_default_inputs(&in);\n"
        "    for (;;) if (eight_step(&st, &in, &out, 0.0, 0.05)) break;\n    return 0; }\n"
    )

    def link(*extra: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            ["avr-gcc", "-mmcu=atmega328p", "-Os", "-std=c99", *extra, f"-I{source.parent}",
             str(source), str(main), "-o", str(tmp_path / "eight.elf")],
            capture_output=True, text=True, timeout=120,
        )  # fmt: skip

    assert "not within region" in link().stderr  # the texts overflow its RAM
    done = link("-DGRL_NO_ERROR_TEXTS")
    assert done.returncode == 0, done.stderr
