"""The live status line of `grl bridge` and `grl robot` (grl.progress.Status): plain
lines every --status seconds off a terminal, one line redrawn in place on a terminal
with the reports printed above it."""

from __future__ import annotations

import io
import re
import sys

import pexpect  # the test extra installs it: these tests must run, not skip
import pytest
from bridge_helpers import ROOT, Feed, commanding, endpoint, laser_scan

from grl.progress import Status

TWIST = "geometry_msgs/msg/Twist"
CREEP = """
(define-input sonar (make-vector 16 3000.0))
(define-output base (rt-vector 0.5 (+ 100.0 (vector-ref sonar 0))))
"""
UNNAMED = "a publisher that does not name itself (not grl)"
STATUS = re.compile(r"status: (\d+\.\d) Hz, late (\d+\.\d) ms, ")


@pytest.mark.slow
def test_the_bridge_status_off_a_terminal_is_a_plain_line_now_and_then(tmp_path, grl, peer):
    program = tmp_path / "creep.grl"
    program.write_text(CREEP)
    ep = endpoint()
    p = peer(listen=ep)
    bridge = grl("bridge", str(program), "--connect", ep, "--status", "0.3")
    line = bridge.wait_for("stale: scan", stderr=True)  # no scan yet
    assert STATUS.match(line), line
    assert "base zero" in line and line.rstrip().endswith("commanders: this bridge only")
    feed = Feed(p, laser_scan([2.0] * 360))
    feed.running.set()
    line = bridge.wait_for("stale: none", stderr=True)
    line = bridge.wait_for("base (rt-vector 0.5 1900.0)", stderr=True)
    rate = float(STATUS.match(line).group(1))
    assert rate > 0
    other = peer(connect=ep)
    with commanding(other, 0.125):
        line = bridge.wait_for(f"commanders: this bridge and {UNNAMED}", stderr=True)
        assert "base zero" in line  # it holds the robot while the other commands
    feed.stop()
    assert bridge.finish(interrupt=True) == 0
    assert "\r" not in bridge.stderr and "\x1b[" not in bridge.stderr  # no terminal frames


@pytest.mark.slow
def test_the_robot_status_names_its_commanders(tmp_path, grl):
    ep = endpoint()
    robot = grl("robot", "--listen", ep, "--status", "0.3")
    line = robot.wait_for("status: ", stderr=True)
    assert STATUS.match(line), line
    assert "cmd_vel silent: stopped, commanders: none" in line
    (tmp_path / "spin.grl").write_text("(define-output base (rt-vector 0.5 0.0))\n")
    bridge = grl("bridge", str(tmp_path / "spin.grl"), "--connect", ep)
    line = robot.wait_for("cmd_vel (0.50 rad/s, 0 mm/s)", stderr=True)
    assert f"commanders: grl pid {bridge.proc.pid} on " in line
    assert bridge.finish(interrupt=True) == 0
    assert robot.finish(interrupt=True) == 0
    assert "\r" not in robot.stderr


@pytest.mark.slow
def test_no_status_with_status_0(tmp_path, grl, peer):
    (tmp_path / "spin.grl").write_text("(define-output base (rt-vector 0.5 0.0))\n")
    ep = endpoint()
    p = peer(listen=ep)
    p.record("cmd_vel")
    bridge = grl("bridge", str(tmp_path / "spin.grl"), "--connect", ep, "--status", "0")
    for _ in range(30):  # a second and a half of commands: a 0.3 s status would show
        p.wait("cmd_vel", TWIST, lambda m: True)
    assert bridge.finish(interrupt=True) == 0
    assert "status:" not in bridge.stderr
    assert "commands sent:" in bridge.stdout


@pytest.mark.slow
def test_on_a_terminal_the_line_is_redrawn_in_place(tmp_path, peer):
    program = tmp_path / "creep.grl"
    program.write_text(CREEP)
    ep = endpoint()
    p = peer(listen=ep)
    child = pexpect.spawn(
        sys.executable,
        ["-m", "grl", "bridge", str(program), "--connect", ep],
        cwd=str(ROOT),
        encoding="utf-8",
        timeout=20,
        dimensions=(24, 200),
    )
    try:
        child.expect(r"\rstatus: \d+\.\d Hz, late \d+\.\d ms, stale: scan, ")
        # a report comes above the status line: the line cleared, the report, the line again
        child.expect(r"\x1b\[K\r\x1b\[Kscan: no message yet: the robot gets zero commands[^\n]*\n")
        child.expect(r"status: ")
        child.expect(r"\rstatus: \d+\.\d Hz, late \d+\.\d ms, stale: scan, base zero, ")
        child.expect(r"\x1b\[K")
        feed = Feed(p, laser_scan([2.0] * 360))
        feed.running.set()
        child.expect(r"\r\x1b\[Kscan: messages again: the program drives\r?\n")
        child.expect(r"\rstatus: [^\r]*stale: none, base \(rt-vector 0\.5 1900\.0\)")
        child.sendintr()
        child.expect(r"\r\x1b\[K")  # cleared before the summary
        child.expect("ran \\d+ cycles")
        child.expect(pexpect.EOF)
        feed.stop()
    finally:
        child.close(force=True)
    assert child.exitstatus == 0


class Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_the_status_component_on_a_terminal_and_off_one(monkeypatch):
    clock = [100.0]
    monkeypatch.setattr("grl.progress.time.monotonic", lambda: clock[0])
    tty = Tty()
    s = Status("status", every=10.0, stream=tty)
    s.update(lambda: "one")
    assert tty.getvalue() == "\rstatus: one\x1b[K"
    s.update(lambda: "not yet")  # within the redraw period: not drawn, not even computed
    clock[0] += 0.3
    s.update(lambda: "two")
    s.note("a report")
    s.close()
    assert tty.getvalue() == (
        "\rstatus: one\x1b[K\rstatus: two\x1b[K\r\x1b[Ka report\nstatus: two\x1b[K\r\x1b[K"
    )
    log = io.StringIO()
    s = Status("status", every=10.0, stream=log)
    s.update(lambda: "early")  # the first plain line comes after `every`
    s.note("a report")
    clock[0] += 10.0
    s.update(lambda: "three")
    clock[0] += 5.0
    s.update(lambda: "too soon")
    s.close()
    assert log.getvalue() == "a report\nstatus: three\n"
    quiet = Tty()
    s = Status("status", every=0, stream=quiet)
    s.update(lambda: "never")
    s.note("a report")
    assert quiet.getvalue() == "a report\n"


def test_a_terminal_that_hung_up_ends_the_status_line_without_an_error():
    # after SIGHUP (the terminal or ssh session closed) a write to it fails with EIO: the
    # status line must not raise in the bridge's output callback or in its close, which
    # comes before the recording's close
    import os
    import pty

    master, slave = pty.openpty()
    tty = open(slave, "w", closefd=False)
    try:
        s = Status("status", every=10.0, stream=tty)
        s.update(lambda: "running")
        os.close(master)  # the terminal hangs up
        s.update(lambda: "not shown")
        s.note("a report")
        s.close()
        calls: list[str] = []
        s.update(lambda: calls.append("computed") or "")
        assert not calls  # nothing more is drawn, not even computed
    finally:
        try:
            tty.close()  # (its flush of what the terminal did not take fails again)
        except OSError:
            pass
        os.close(slave)
