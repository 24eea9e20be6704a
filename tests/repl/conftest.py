"""`repl`: spawns `grl repl` in a real pseudo-terminal (pexpect), typed as a user would;
`session`: a Session without a terminal or a running loop."""

import os
import sys

import pexpect  # the test extra installs it: these tests must run, not skip
import pytest

from grl_repl.session import Session

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TIMEOUT = 20


@pytest.fixture
def repl(tmp_path):
    children = []

    def spawn(*args: str):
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
        child.expect("grl>")
        return child

    yield spawn
    for child in children:
        if child.isalive():
            child.terminate(force=True)


@pytest.fixture
def session():
    """A session with no loop running; what it writes is kept in `session.out`."""
    out: list[str] = []
    s = Session(write=out.append, run=False)
    s.out = out
    yield s
    s.close()
