"""What one fuzz case does. It runs in a child process (fuzz_pool forks one per batch
of cases, and a new one when a case ends its child), so a case may crash, loop or
fill memory without touching the suite.

A case is a dict: `mode` (eval, check, redefine; exec for the harness's own tests),
`text` (the mutated program), `source` (the seed's path, used as the source name),
`cycles`, `soft` (CPU seconds a phase may take before the case is stopped), `hard`
(wall seconds before the server kills it) and `seed`. The result is a
dict whose `status` is one of

    ok         the program loaded and every cycle ran
    rejected   load/eval raised a GrlError (the error is described)
    run-error  a cycle raised a GrlError
    exit       the program called (exit) or (emergency-exit): the runtime raised
               ProgramExit (a GrlError carrying the status), `grl check` returned the
               status. A bare SchemeExit (the Scheme layer's own signal, a BaseException)
               leaving the runtime or the command line is an escape: the runtime
               reports exit as ProgramExit
    timeout    the soft limit fired while the program's own compile-time Scheme was
               running: the program loops (accepted, it is the program's doing)
    hang       the soft limit fired in grl's own code (reader, linker, code generator,
               a cycle), or the case had to be killed (see fuzz_pool)
    escape     an exception other than GrlError left load/eval/step/check
    violation  a guarantee broke: a failed cycle committed something, a rejected
               redefinition changed the running program, `grl check` printed a traceback
    crash      the process died (a signal, or no result; see fuzz_pool)

The first five are what grl may do with a bad program; the last four fail the suite.
"""

from __future__ import annotations

import io
import math
import os
import random
import signal
import sys
import time
from collections.abc import Callable
from contextlib import contextmanager, redirect_stderr, redirect_stdout
from functools import cache

import numpy as np

from grl import Runtime
from grl.errors import GrlError, ProgramExit
from grl.reader import write_string

FAILURES = ("escape", "hang", "violation", "crash")
"""The statuses that fail the suite; ok, rejected, run-error, exit and timeout do not."""

INPUT_VALUES = [0.0, -1.0, 1e308, -1e308, math.inf, -math.inf, 5e-324, 3000.0, math.nan]
"""What the host feeds a number input now and then (NaN may be refused: an InputError)."""


READING = ("reader.py", "lexer.py", "builder.py", "diagnose.py", "numbers.py")
"""The reader's files that parse text (the rest of grl/reader, data and the printer, is
used by every Scheme program)."""


class CaseTimeout(BaseException):
    """Raised by the soft time limit; a BaseException, so no `except Exception` in grl
    takes it for an error of the program."""

    def __init__(self, where: str) -> None:
        super().__init__(where)
        self.where = where


class _Capped(io.TextIOBase):
    """A text sink that keeps the first `limit` characters: a program that prints in a
    loop cannot fill the memory."""

    def __init__(self, limit: int = 65536) -> None:
        self.parts: list[str] = []
        self.size = 0
        self.limit = limit

    def writable(self) -> bool:
        return True

    def write(self, s: str) -> int:
        if self.size < self.limit:
            self.parts.append(s[: self.limit - self.size])
            self.size += len(self.parts[-1])
        return len(s)

    def getvalue(self) -> str:
        return "".join(self.parts)


_phase = "start"


def _grl_part(filename: str) -> str | None:
    """`reader`, `compiler`, ... for a file of the grl package; None for others."""
    parts = filename.replace("\\", "/").split("/")
    if "grl" in parts[:-1]:
        i = len(parts) - 1 - parts[::-1].index("grl")
        return parts[i + 1] if i + 2 < len(parts) else "grl"
    return None


def _where(frame) -> str:
    """Whose code was running when the soft limit fired: `scheme` (the program's own
    compile-time evaluation) or the part of grl that should never take that long."""
    stack = []
    while frame is not None:
        stack.append((frame.f_code.co_filename, frame.f_code.co_name))
        frame = frame.f_back
    if any(f.startswith("<grl step") for f, _ in stack) or _phase == "step":
        return "cycle"
    if any(
        _grl_part(f) == "compiler" or (_grl_part(f) == "runtime" and n == "_link") for f, n in stack
    ):
        return "link"
    if any(_grl_part(f) == "reader" and f.rsplit("/", 1)[-1] in READING for f, _ in stack):
        return "reader"
    if _phase in ("eval", "check"):
        return "scheme"
    return _phase


def _expired(signum, frame) -> None:
    # once: a second one could land in the handler of the first; if something in grl
    # swallows it, the case runs on until the server kills it (a hang)
    signal.setitimer(signal.ITIMER_PROF, 0)
    raise CaseTimeout(_where(frame))


def _frames(tb, last: int = 30) -> list[str]:
    """The traceback's innermost frames as `path:line in function`, paths from the
    package up (walked by hand: a RecursionError's traceback has 60,000 frames)."""
    entries = []
    while tb is not None:
        entries.append((tb.tb_frame.f_code, tb.tb_lineno))
        tb = tb.tb_next
    return [
        f"{_short(code.co_filename)}:{line} in {code.co_name}" for code, line in entries[-last:]
    ]


@cache
def _roots() -> tuple[tuple[str, str], ...]:
    """(folder, name) of the grl package this process imported and of the tests: a frame's
    file is named from them by where it is, not by a `/grl/` in its path, which any
    checkout in a folder named grl has (`/src/grl/tests/...` is tests/, not grl/)."""
    import grl

    package = os.path.dirname(os.path.realpath(grl.__file__))
    tests = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
    return ((package, "grl"), (tests, "tests"))


def _short(filename: str) -> str:
    """`grl/runtime/runtime.py` for a file of the package, `tests/...` for a test's, and
    anything else (`<string>`, generated code, the standard library) as it is."""
    if filename.startswith("<"):
        return filename
    path = os.path.realpath(filename)
    for folder, name in _roots():
        if path.startswith(folder + os.sep):
            return name + "/" + os.path.relpath(path, folder).replace(os.sep, "/")
    return filename.replace("\\", "/")


def _escape(e: BaseException) -> dict:
    """The exception that escaped; its signature names the innermost function of grl it
    came through (without the line, so that an edit elsewhere in the file keeps it)."""
    frames = _frames(e.__traceback__)
    own = [f for f in frames if f.startswith("grl/")] or frames or ["?:0 in ?"]
    place, function = own[-1].split(" in ", 1)
    innermost = f"{place.rsplit(':', 1)[0]} in {function}"
    return {
        "status": "escape",
        "phase": _phase,
        "type": type(e).__name__,
        "message": str(e)[:300],
        "frames": frames[-8:],
        "signature": f"{type(e).__name__} from {innermost}",
    }


def _error(e: GrlError) -> dict:
    """A GrlError described; formatting it must work (a failure there is an escape)."""
    text = e.format()
    if not isinstance(text, str) or not text:
        raise AssertionError(f"{type(e).__name__}.format() gave {text!r}")
    return {
        "class": type(e).__name__,
        "located": e.span is not None,
        "first_line": text.splitlines()[0][:200],
    }


def _exit(e: ProgramExit) -> dict:
    return {"status": "exit", "phase": _phase, "code": e.status}


def _is_exit(e: GrlError) -> bool:
    return isinstance(e, ProgramExit)


def run_case(case: dict, report: Callable[[str], None]) -> dict:
    """Run one case; `report(phase)` tells the parent where the case is, in case it must
    be killed.

    Each phase (evaluating the program, running its cycles) has `soft` CPU seconds, and
    so has each link within a phase: a link is not blamed for the time the program's
    own Scheme took before it, nor the Scheme for a slow link."""
    global _phase
    soft = case["soft"]

    def phase(name: str) -> None:
        global _phase
        _phase = name
        report(name)
        signal.setitimer(signal.ITIMER_PROF, soft)

    _phase = "start"
    sys.stdout = sys.stderr = _Capped()  # (display ...) and the like go nowhere
    signal.signal(signal.SIGPROF, _expired)
    # CPU time, not wall time: a loaded machine slows a case without stopping it
    signal.setitimer(signal.ITIMER_PROF, soft)
    started = time.process_time()
    try:
        try:
            with _link_budget(soft):
                result = MODES[case["mode"]](case, phase)
        finally:  # first of all: describing what happened must not be cut short
            signal.setitimer(signal.ITIMER_PROF, 0)
    except CaseTimeout as e:
        where = e.where
        result = {
            "status": "timeout" if where == "scheme" else "hang",
            "phase": _phase,
            "where": where,
        }
    except BaseException as e:  # what the suite looks for
        result = _escape(e)
    _phase = "done"
    return {**result, "cpu": round(time.process_time() - started, 4)}


@contextmanager
def _link_budget(soft: float):
    """Give every Runtime._link a budget of its own, then give the phase what it had
    left. (The child is thrown away after its batch, so the patch goes with it.)"""
    original = Runtime._link

    def link(self, *args, **kwargs):
        left = signal.getitimer(signal.ITIMER_PROF)[0]
        signal.setitimer(signal.ITIMER_PROF, soft)
        try:
            out = original(self, *args, **kwargs)
        except CaseTimeout:
            raise
        except BaseException:
            signal.setitimer(signal.ITIMER_PROF, max(left, 1e-6))
            raise
        signal.setitimer(signal.ITIMER_PROF, max(left, 1e-6))
        return out

    Runtime._link = link
    try:
        yield
    finally:
        Runtime._link = original


# --- the modes ---------------------------------------------------------------------------


def _eval(case: dict, phase: Callable[[str], None]) -> dict:
    """Runtime.eval of the mutated program (Runtime.load of it written to a file, when
    the case says `load`), then `cycles` steps with odd inputs now and then."""
    rt = Runtime(dt=0.01)
    path = _write(case) if case.get("load") else None
    phase("eval")
    try:
        if path:
            rt.load(path)
        else:
            rt.eval(case["text"], case["source"])
    except GrlError as e:
        return _exit(e) if _is_exit(e) else {"status": "rejected", "error": _error(e)}
    phase("step")
    return _cycles(rt, case)


def _cycles(rt: Runtime, case: dict) -> dict:
    rng = random.Random(case["seed"])
    inputs = [n for n, c in rt.table.cells.items() if c.role == "input"]
    refused = 0
    for k in range(case["cycles"]):
        if k % 7 == 3 and inputs:
            name = rng.choice(inputs)
            try:
                rt.set_input(name, _odd_value(rng, rt.value(name)))
            except GrlError:
                refused += 1
        cycle, now = rt.cycle, rt.time
        try:
            rt.step()
        except GrlError as e:
            if _is_exit(e):
                return _exit(e)
            error = _error(e)
            if (rt.cycle, rt.time) != (cycle, now):
                return {
                    "status": "violation",
                    "phase": "step",
                    "detail": f"a failed cycle moved the clock from cycle {cycle} to "
                    f"{rt.cycle}: {error['first_line']}",
                }
            try:  # the same cycle again, from the same state: it must fail the same way
                rt.step()
            except GrlError:
                pass
            else:
                return {
                    "status": "violation",
                    "phase": "step",
                    "detail": f"cycle {cycle} failed, then ran when retried: the failed "
                    f"cycle changed something ({error['first_line']})",
                }
            return {"status": "run-error", "cycles": k, "error": error, "refused": refused}
    for name in rt.names():
        write_string(rt.value(name))  # every value a host reads can be printed
    return {"status": "ok", "cycles": case["cycles"], "refused": refused}


def _odd_value(rng: random.Random, now: object) -> object:
    """A value of the input's own shape, or near it, from the odd end of the range."""
    if isinstance(now, bool):
        return rng.choice([True, False])
    if isinstance(now, np.ndarray):
        if now.dtype.kind == "b":
            if rng.random() < 0.2:
                return rng.random() < 0.5  # a scalar where a vector is wanted
            return np.full(now.shape, rng.random() < 0.5)
        values = [rng.choice(INPUT_VALUES) for _ in range(now.size)]
        if now.dtype.kind in "iu":
            values = [rng.choice([0, -1, 2**40]) for _ in range(now.size)]
        return np.array(values).reshape(now.shape) if rng.random() < 0.9 else values[:-1]
    if isinstance(now, int):
        return rng.choice([0, -1, 10**20, 1.5])
    if isinstance(now, float):
        return rng.choice(INPUT_VALUES)
    return now


def _check(case: dict, phase: Callable[[str], None]) -> dict:
    """`grl check` on the mutated program written to a file."""
    from grl.cli import main

    path = _write(case)
    out, err = _Capped(), _Capped()
    phase("check")
    with redirect_stdout(out), redirect_stderr(err):
        rc = main(["check", path])
    out, err = out.getvalue(), err.getvalue()
    if "Traceback" in err or type(rc) is not int:
        return {
            "status": "violation",
            "phase": "check",
            "detail": f"grl check returned {rc!r}; stdout {out[-300:]!r}; stderr {err[-600:]!r}",
        }
    if rc == 0 and f"{path}: ok" in out:
        return {"status": "ok"}
    if rc == 1 and err.strip():
        first = err.splitlines()[0]
        return {
            "status": "rejected",
            "error": {
                "class": "cli",
                "located": first.startswith(path + ":"),
                "first_line": first.replace(path, os.path.basename(path))[:200],
            },
        }
    return {"status": "exit", "phase": "check", "code": rc}  # the program's (exit rc)


def _write(case: dict) -> str:
    """The mutated program written to a file named like its seed; the file's path."""
    path = os.path.join(case["dir"], os.path.basename(case["source"]))
    with open(path, "w", encoding="utf-8") as f:
        f.write(case["text"])
    return path


def _redefine(case: dict, phase: Callable[[str], None]) -> dict:
    """The seed program runs; the mutated program is evaluated over it as a redefinition.
    Rejected, it must leave the running program exactly as it was: stepped side by side
    with an untouched copy, every named signal has the same value in every cycle (and a
    cycle fails in both or in neither).

    Only for seeds whose network calls no Scheme procedure at run time (fuzz_reduce
    picks them): a rejected transaction does not undo plain Scheme side effects
    (SPEC §4), and a lifted procedure would see them."""
    rt, control = Runtime(dt=0.01), Runtime(dt=0.01)
    for r in (rt, control):
        r.eval(case["original"], case["source"])
        r.step(10)
    phase("eval")
    try:
        rt.eval(case["text"], case["source"])
    except GrlError as e:
        rejected = _exit(e) if _is_exit(e) else {"status": "rejected", "error": _error(e)}
    else:
        phase("step")
        return _cycles(rt, case)
    phase("step")
    for _ in range(case["cycles"]):
        got, want = _try_step(rt), _try_step(control)
        if got != want:
            return {
                "status": "violation",
                "phase": "step",
                "detail": f"after a rejected redefinition ({rejected.get('error')}), "
                f"cycle {control.cycle} gave {got or 'no error'}, "
                f"not {want or 'no error'}",
            }
        if want:
            break  # the running program fails the same way with or without it
        if rt.names() != control.names():
            return {
                "status": "violation",
                "phase": "step",
                "detail": f"after a rejected redefinition the signals are {rt.names()}, "
                f"not {control.names()}",
            }
        for name in control.names():
            got, want = write_string(rt.value(name)), write_string(control.value(name))
            if got != want:
                return {
                    "status": "violation",
                    "phase": "step",
                    "detail": f"after a rejected redefinition ({rejected.get('error')}), "
                    f"{name} is {got} in cycle {rt.cycle - 1}, not {want}",
                }
    return rejected


def _try_step(rt: Runtime) -> str:
    """Step once; the error's first line if the cycle failed, else ''."""
    try:
        rt.step()
    except GrlError as e:
        return _error(e)["first_line"]
    return ""


def _exec(case: dict, phase: Callable[[str], None]) -> dict:
    """Python code, for the harness's own tests (a crash, a hang, an escape on purpose)."""
    phase("exec")
    exec(case["text"], {"phase": phase})
    return {"status": "ok"}


MODES = {"eval": _eval, "check": _check, "redefine": _redefine, "exec": _exec}
