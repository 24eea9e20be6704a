"""The fuzz suite's watchdog: cases in throw-away processes, with two time limits.

`Pool(jobs)` starts `jobs` server processes (this file run as a script). A server
imports grl once; for each batch of cases it reads (one JSON line on stdin) it forks a
child that runs the cases one after the other, each with a fresh Runtime
(fuzz_cases.run_case), and answers with one JSON line of results on stdout. So a case
costs a Runtime, not an interpreter start; whatever a case does (loop, recurse until
the C stack ends, fill memory, print) happens in a child that is thrown away after the
batch, or at once when the case kills it; the rest of the batch then runs in a new
child. Batches are fixed slices of the case list, so the results do not depend on how
many servers there are.

How a case is bounded:

- the soft limit, `soft` seconds of CPU time, is a SIGPROF timer in the child; it
  raises a BaseException where the case is, which tells whose code was running (see
  fuzz_cases: a program looping at compile time is a `timeout`, grl's own code a `hang`);
- the hard limits: a case still running after `cpu_limit(soft)` CPU seconds (stuck in
  C code, or something swallowed the soft limit) is ended by the kernel (RLIMIT_CPU,
  SIGXCPU); one that has not answered after `hard` seconds of wall time (asleep,
  deadlocked) is killed by the server with SIGKILL. Either is a `hang` in the phase the
  case last reported;
- memory: the child's address space is limited (RLIMIT_AS, `MEMORY_BYTES`), so a
  runaway allocation is a MemoryError in the child rather than a loaded machine.

POSIX only (fork, SIGPROF, setrlimit), like the deployment targets of a robot host.
"""

from __future__ import annotations

import json
import math
import os
import select
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]

MEMORY_BYTES = 3 * 1024**3
"""Address space a case may use: room for the 512 MB C stack the Scheme asks for."""


def cpu_limit(soft: float) -> float:
    """CPU seconds after which the kernel ends a case that the soft limit did not stop."""
    return 2 * soft + 2


HARNESS_FAILED = 4
"""A child's exit status after it reported a failure of the harness as its case's result."""


class Pool:
    """Servers that run batches of cases, `jobs` batches at a time."""

    def __init__(self, jobs: int = 1) -> None:
        env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
        self.jobs = max(1, jobs)
        self._servers = [
            subprocess.Popen(
                [sys.executable, str(Path(__file__).resolve())],
                cwd=ROOT,
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                text=True,
                bufsize=1,
                env=env,
            )
            for _ in range(self.jobs)
        ]

    def run(self, cases: list[dict], batch: int = 25) -> list[dict]:
        """The result of every case, in order (each with the case's `id`)."""
        batches = [list(range(i, min(i + batch, len(cases)))) for i in range(0, len(cases), batch)]
        results: list[dict | None] = [None] * len(cases)
        todo = iter(batches)
        lock = threading.Lock()
        failures: list[BaseException] = []

        def serve(server: subprocess.Popen) -> None:
            try:
                while True:
                    with lock:
                        idx = next(todo, None)
                    if idx is None:
                        return
                    server.stdin.write(json.dumps([cases[i] for i in idx]) + "\n")
                    server.stdin.flush()
                    line = server.stdout.readline()
                    if not line:
                        raise RuntimeError(f"a fuzz server ended (status {server.poll()})")
                    for i, r in zip(idx, json.loads(line)):
                        results[i] = {**r, "id": cases[i].get("id")}
            except BaseException as e:  # reported by run
                failures.append(e)

        threads = [threading.Thread(target=serve, args=(s,)) for s in self._servers]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        if failures:
            raise failures[0]
        return results  # type: ignore[return-value]

    def close(self) -> None:
        for s in self._servers:
            s.stdin.close()
        for s in self._servers:
            try:
                s.wait(timeout=10)
            except subprocess.TimeoutExpired:
                s.kill()
                s.wait()


# --- the server ----------------------------------------------------------------------------


def _send(fd: int, message: dict) -> None:
    data = (json.dumps(message) + "\n").encode()
    while data:
        data = data[os.write(fd, data) :]


def _child(cases: list[dict], w: int) -> None:
    """Run `cases` in order, sending each result (and the phases on the way)."""
    import resource

    from fuzz_cases import run_case

    devnull = os.open(os.devnull, os.O_RDWR)
    for fd in (0, 1, 2):  # nothing a case prints can reach the server's answers
        os.dup2(devnull, fd)
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    if hard == resource.RLIM_INFINITY or hard > MEMORY_BYTES:
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_BYTES, hard))
    cpu_hard = resource.getrlimit(resource.RLIMIT_CPU)[1]
    for case in cases:
        # the CPU limit the kernel enforces, C code or not: SIGXCPU ends the child
        usage = resource.getrusage(resource.RUSAGE_SELF)
        cpu = usage.ru_utime + usage.ru_stime + cpu_limit(case["soft"])
        resource.setrlimit(resource.RLIMIT_CPU, (math.ceil(cpu), cpu_hard))
        result = run_case(case, lambda phase: _send(w, {"phase": phase}))
        _send(w, result)


def _run_batch(cases: list[dict]) -> list[dict]:
    results: list[dict] = []
    while len(results) < len(cases):
        results.extend(_run_forked(cases[len(results) :]))
    return results


def _run_forked(cases: list[dict]) -> list[dict]:
    """Run `cases` in one child until it ends or a case kills it; the results so far."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: run the cases, answer, leave without cleanup
        code = 0
        try:
            os.close(r)
            _child(cases, w)
        except BaseException as e:
            code = HARNESS_FAILED  # the current case's result says why
            try:
                _send(w, {"status": "crash", "detail": f"the harness failed: {e!r}"})
            except BaseException:
                code = 3
        finally:
            os._exit(code)
    os.close(w)
    results: list[dict] = []
    deadline = time.monotonic() + cases[0]["hard"]
    buffer, phase, killed = b"", "start", False
    while len(results) < len(cases):
        left = deadline - time.monotonic()
        if left <= 0:
            os.kill(pid, signal.SIGKILL)
            killed = True
            break
        ready, _, _ = select.select([r], [], [], left)
        if not ready:
            continue
        data = os.read(r, 65536)
        if not data:
            break
        buffer += data
        *lines, buffer = buffer.split(b"\n")
        for line in lines:
            message = json.loads(line)
            if "phase" in message and "status" not in message:
                phase = message["phase"]
            else:
                results.append(message)
                phase = "start"
                if len(results) < len(cases):
                    deadline = time.monotonic() + cases[len(results)]["hard"]
    os.close(r)
    _, status = os.waitpid(pid, 0)
    if len(results) == len(cases) or (
        not killed and os.WIFEXITED(status) and os.WEXITSTATUS(status) == HARNESS_FAILED
    ):
        return results
    hard = cases[len(results)]["hard"]
    if killed:
        results.append(
            {
                "status": "hang",
                "phase": phase,
                "where": "killed",
                "detail": f"no answer after {hard} s (the soft limit did not stop it)",
            }
        )
    elif os.WIFSIGNALED(status) and os.WTERMSIG(status) == signal.SIGXCPU:
        limit = cpu_limit(cases[len(results)]["soft"])
        results.append(
            {
                "status": "hang",
                "phase": phase,
                "where": "killed",
                "detail": f"ended by the CPU limit ({limit:g} s; the soft limit did not stop it)",
            }
        )
    elif os.WIFSIGNALED(status):
        results.append(
            {
                "status": "crash",
                "phase": phase,
                "detail": f"died of {signal.Signals(os.WTERMSIG(status)).name}",
            }
        )
    else:
        results.append(
            {
                "status": "crash",
                "phase": phase,
                "detail": f"exited with status {os.waitstatus_to_exitcode(status)} and no result",
            }
        )
    return results


WARM_PARTS = ("reader", "scheme", "signals", "compiler", "runtime", "plans", "behaviors", "sim")
"""The parts of grl a server imports whole before it forks (the hosts that need a network
or an optional extra are left out)."""


def _warm_up(tmp: str) -> None:
    """Import and run everything a case may use, once, before any fork: a child then
    neither pays first-use costs nor imports a module from disk that an edit has made
    newer than the ones already in memory (a run tests one version of the code)."""
    import importlib
    import pkgutil
    from contextlib import redirect_stdout

    from fuzz_mutations import seeds

    from grl import Runtime
    from grl.cli import main

    for part in WARM_PARTS:
        package = importlib.import_module(f"grl.{part}")
        for info in pkgutil.walk_packages(package.__path__, f"grl.{part}."):
            importlib.import_module(info.name)
    path = os.path.join(tmp, "warm-up.grl")
    for text in seeds().values():
        rt = Runtime()
        rt.eval(text)
        rt.step(5)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        with open(os.devnull, "w") as sink, redirect_stdout(sink):
            main(["check", path])


def serve() -> None:
    import gc
    import tempfile

    import fuzz_cases  # noqa: F401  (imported once, before any fork)

    with tempfile.TemporaryDirectory(prefix="grl-fuzz-") as tmp:
        _warm_up(tmp)
        gc.collect()
        gc.freeze()  # the children's collector leaves the server's objects (and pages) alone
        for line in sys.stdin:
            cases = [{**c, "dir": tmp} for c in json.loads(line)]
            print(json.dumps(_run_batch(cases)), flush=True)


if __name__ == "__main__":
    sys.path.insert(0, str(HERE))
    serve()
