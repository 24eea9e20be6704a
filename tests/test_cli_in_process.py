"""The `grl_cli` fixture (tests/cli_in_process.py) runs a command as a process would and
leaves the test's process as it found it."""

from __future__ import annotations

import os
import signal
import sys


def test_a_command_leaves_the_process_as_it_was(grl_cli, tmp_path):
    handlers = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    cwd, env, stdout = os.getcwd(), dict(os.environ), sys.stdout
    (tmp_path / "go.grl").write_text("(define-output base (rt-vector 0.0 100.0))\n")
    r = grl_cli("sim", "go.grl", "--cycles", "3", cwd=tmp_path)  # a file of the cwd
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("simulated 3 cycles")
    assert {s: signal.getsignal(s) for s in handlers} == handlers
    assert (os.getcwd(), dict(os.environ), sys.stdout) == (cwd, env, stdout)


def test_standard_input_usage_errors_and_exit_statuses(grl_cli, tmp_path):
    src = tmp_path / "echo.scm"
    src.write_text("(display (read-line)) (exit 5)\n")
    assert (grl_cli("scheme", src, input="hello\n").stdout, grl_cli("scheme", src).stdout) == (
        "hello",
        "#<eof>",
    )
    assert grl_cli("scheme", src, input="x\n").returncode == 5
    r = grl_cli("sim", src, "--cycles", "-1")
    assert r.returncode == 2 and r.stderr.splitlines()[-1].startswith("grl sim: error: ")
