"""Options of the whole test suite, and the `repl` fixture the REPL and bridge tests share."""

from __future__ import annotations

import os
import sys

import pexpect  # the test extra installs it: these tests must run, not skip
import pytest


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

    def spawn(*args: str, prompt: bool = True):
        env = dict(
            os.environ,
            XDG_DATA_HOME=str(tmp_path),
            PROMPT_TOOLKIT_NO_CPR="1",
            TERM="xterm",
            COLUMNS="120",
            LINES="40",
        )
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
