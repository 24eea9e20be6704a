"""Options of the whole test suite; the `grl_cli` fixture (the command line in process) and
the `repl` fixture the REPL and bridge tests share."""

from __future__ import annotations

import os

# DDS discovery is multicast by default: every participant the test suite makes (in this process
# or in a process it starts, which inherits the environment) talks on 127.0.0.1 only, whatever the
# caller's environment says. Set before anything can import cyclonedds, which reads it once.
# tests/bridge/test_dds_loopback.py checks that it is in force. Participants announce themselves
# every second (Cyclone's default is 30 s), so a first announcement a loaded machine lost is
# made good within a second, not after a test's whole run.
LOOPBACK_CYCLONEDDS_URI = (
    '<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface address="127.0.0.1"/>'
    "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
    "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>"
    '<Peers><Peer address="127.0.0.1"/></Peers><SPDPInterval>1s</SPDPInterval></Discovery>'
    "</Domain></CycloneDDS>"
)
os.environ["CYCLONEDDS_URI"] = LOOPBACK_CYCLONEDDS_URI

import sys  # noqa: E402
from pathlib import Path  # noqa: E402

import pexpect  # noqa: E402  # the test extra installs it: these tests must run, not skip
import pytest  # noqa: E402
import zmq  # noqa: E402  # the test extra installs it (jupyter_client's)


def _unclosed_context(self) -> None:
    # pyzmq's Context.__del__ destroys an unclosed context; when the collector finalizes it
    # in one cycle with its sockets, their weak references are gone first, destroy() cannot
    # close them and term() waits for them forever, in whatever test happens to collect
    # (a kernel test's client left to the collector hung an MCAP test in CI). Tell it
    # instead, and leave the context to the process's end.
    if not self._shadow and not self.closed:
        import warnings

        warnings.warn(f"unclosed zmq context {self}", ResourceWarning, stacklevel=2)


zmq.Context.__del__ = _unclosed_context
from cli_in_process import CLIResult, run_grl_in_process  # noqa: E402

# GRL_TEST_BACKEND=c: every Runtime a test makes without naming its back end runs on the C
# back end, to find where the two differ (docs/c-backend.md, "The test suite on C"). A check
# by hand: CI runs the tests as they are, tests/backends comparing the two back ends.
ON_C = os.environ.get("GRL_TEST_BACKEND") == "c"
if ON_C:
    from grl.runtime.runtime import Runtime

    Runtime.__init__.__defaults__ = (0.01, "c")


def c_differences() -> dict[str, str]:
    """tests/c_differences.txt: each test that fails on the C back end by a documented
    difference, and why (GRL_TEST_BACKEND=c marks it a strict xfail)."""
    known: dict[str, str] = {}
    reason = ""
    with open(os.path.join(os.path.dirname(__file__), "c_differences.txt")) as f:
        for line in f.read().splitlines():
            if line.startswith("reason: "):
                reason = line[len("reason: ") :]
            elif line and not line.startswith("#"):
                known[line] = reason
    return known


# The modules written before the `slow` marker whose tests start `python -m grl` or a kernel,
# open sockets, drive a pseudo-terminal or run wall-clock loops: the whole module is slow. A
# new module marks itself (`pytestmark = pytest.mark.slow`) or its tests; this list only
# shrinks (a module moves out of it when its tests run in process).
SLOW_MODULES = frozenset(
    f"tests/{name}.py"
    for name in """
    bridge/test_bridge_embedding bridge/test_bridge_observe bridge/test_bridge_profiles
    bridge/test_bridge_repl bridge/test_bridge_robot bridge/test_bridge_wire
    fuzz/test_fuzz_runtime fuzz/test_fuzz_harness
    kernel/test_install kernel/test_kernel kernel/test_magic kernel/test_notebook
    observe/test_observe_live observe/test_observe_record observe/test_observe_replay
    repl/test_repl_safe repl/test_repl_script repl/test_repl_terminal
    """.split()
)


def pytest_collection_modifyitems(config, items):
    slow = pytest.mark.slow
    known = c_differences() if ON_C else {}
    for item in items:
        path = os.path.relpath(str(item.path), ROOT).replace(os.sep, "/")
        if path in SLOW_MODULES or "repl" in getattr(item, "fixturenames", ()):
            item.add_marker(slow)
        why = known.get(item.nodeid)
        if why is not None:
            item.add_marker(pytest.mark.xfail(reason=f"on C: {why}", strict=True))


def pytest_addoption(parser):
    group = parser.getgroup("grl")
    group.addoption(
        "--slow",
        action="store_true",
        default=False,
        help="run the long profiles (the fuzz suite's: about 60,000 cases)",
    )
    group.addoption(
        "--fuzz-seed",
        default="12",
        help="seed of the fuzz suite's cases (default 12; the same seed gives the same cases)",
    )
    group.addoption(
        "--fuzz-jobs",
        type=int,
        default=None,
        help="processes the fuzz suite runs cases in (default: 2, or 1 on one core)",
    )


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIMEOUT = 20


@pytest.fixture
def repl(tmp_path):
    """Spawns `grl repl ARGS` in a real pseudo-terminal (pexpect), typed as a user would."""
    children = []

    def spawn(*args: str, prompt: bool = True, cpr: bool = False):
        # cpr: prompt_toolkit asks the terminal where its cursor is (and shows the
        # toolbar only once told); the test answers (tests/repl/repl_screen.py), so it
        # reads the first prompt itself
        env = dict(
            os.environ,
            XDG_DATA_HOME=str(tmp_path),
            TERM="xterm",
            COLUMNS="120",
            LINES="40",
        )
        if not cpr:
            env["PROMPT_TOOLKIT_NO_CPR"] = "1"
        prompt = prompt and not cpr
        child = pexpect.spawn(
            sys.executable,
            ["-m", "grl", "repl", *args],
            cwd=ROOT,
            env=env,
            encoding="utf-8",
            timeout=TIMEOUT,
            dimensions=(40, 120),
        )
        children.append(child)
        if prompt:  # a REPL waiting for its robot says so before its first prompt
            child.expect("grl>")
        return child

    yield spawn
    for child in children:
        if child.isalive():
            child.terminate(force=True)


@pytest.fixture
def session():
    """An interactive session (grl.interactive) without a terminal or a running loop, as
    the REPL and the kernel run it; what it writes is kept in `session.out`."""
    from grl.interactive import Session

    out: list[str] = []
    s = Session(write=out.append, run=False)
    s.out = out
    yield s
    s.close()


@pytest.fixture
def grl_cli():
    """`grl_cli(*args, cwd=None, input="")`: `grl ARGS` run in this process by
    `grl.cli.main(argv)` (run_grl_in_process); returns a CLIResult (`.returncode`,
    `.stdout`, `.stderr`). A test that needs a process of its own (signals, a crash's exit
    status, standard input from a pipe, `python -m grl` itself) starts one, marked slow."""

    def run(*args: str | Path, cwd: str | Path | None = None, input: str = "") -> CLIResult:
        return run_grl_in_process([str(a) for a in args], cwd=cwd, stdin=input)

    return run
