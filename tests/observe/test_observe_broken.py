"""A recording cut short or damaged: `grl run FILE --inputs BROKEN.mcap` replays the
complete cycles of one cut short (and says so), and refuses a damaged one with one
located line, never a traceback. The broken files are made from a real recording by
truncating it at many sizes and flipping bits at many offsets; most run in-process
through grl.cli.main (fast), a few through the real command."""

from __future__ import annotations

import random
import re

import pytest
from observe_helpers import EXAMPLES, grl

from grl.cli import main

PROGRAM = str(EXAMPLES / "wall-follow.grl")


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    """A 30 s wall-follow recording (several chunks) and its full replay's rows."""
    path = tmp_path_factory.mktemp("broken") / "run.mcap"
    r = grl("sim", PROGRAM, "--world", "corridor", "--seconds", "30", "--record", str(path))
    assert r.returncode == 0, r.stderr
    full = grl("run", PROGRAM, "--inputs", str(path))
    assert full.returncode == 0 and full.stderr == "", full.stderr
    return path.read_bytes(), full.stdout.splitlines()


def replay(path, capsys) -> tuple[int, list[str], str]:
    """`grl run PROGRAM --inputs PATH` in this process: status, stdout rows, stderr."""
    status = main(["run", PROGRAM, "--inputs", str(path)])  # an exception fails the test
    out, err = capsys.readouterr()
    return status, out.splitlines(), err


def check_outcome(path, status: int, rows: list[str], err: str, full: list[str]) -> str:
    """Either the complete cycles of a file cut short (a prefix of the full replay, with
    a note saying so) or one located error line: which it was."""
    if status == 0:
        note = re.fullmatch(
            rf"note: {re.escape(str(path))} was cut short \(.+\): "
            r"replaying the (\d+) complete cycles? it holds\n",
            err,
        )
        assert note, err
        n = int(note.group(1))
        assert 0 < n <= len(full) - 1 and rows == full[: n + 1]  # the header and n cycles
        return "cut short"
    assert status == 1 and rows == []
    assert err.count("\n") == 1 and err.startswith(f"error: {path}: "), err
    return "error"


@pytest.mark.slow  # hundreds of damaged files: in CI, not in the fast tier
def test_truncated_at_many_sizes(recording, tmp_path, capsys):
    data, full = recording
    sizes = sorted({*range(0, 64, 7), *random.Random(1).sample(range(64, len(data)), 60)})
    seen = {"cut short": 0, "error": 0}
    for size in sizes:
        path = tmp_path / f"cut-{size}.mcap"
        path.write_bytes(data[:size])
        status, rows, err = replay(path, capsys)
        seen[check_outcome(path, status, rows, err, full)] += 1
        if size >= len(data) // 2:  # the first half holds complete chunks: it replays
            assert status == 0, err
    assert len(sizes) >= 60 and seen["cut short"] >= 30


def test_the_end_cut_off_still_replays_every_cycle(recording, tmp_path, capsys):
    data, full = recording
    path = tmp_path / "end.mcap"
    path.write_bytes(data[:-4])  # inside the closing magic bytes: every record is there
    status, rows, err = replay(path, capsys)
    assert status == 0 and rows == full
    assert err == (
        f"note: {path} was cut short (it ends inside its closing bytes): "
        f"replaying the {len(full) - 1} complete cycles it holds\n"
    )


@pytest.mark.slow  # hundreds of damaged files: in CI, not in the fast tier
def test_a_flipped_bit_anywhere_is_found(recording, tmp_path, capsys):
    data, full = recording
    offsets = random.Random(2).sample(range(len(data)), 80)
    seen = {"cut short": 0, "error": 0}
    for k, offset in enumerate(offsets):
        broken = bytearray(data)
        broken[offset] ^= 1 << (k % 8)
        path = tmp_path / f"flip-{offset}.mcap"
        path.write_bytes(broken)
        status, rows, err = replay(path, capsys)
        seen[check_outcome(path, status, rows, err, full)] += 1
        if status == 1:
            assert re.search(r": (damaged (at|before) byte \d+: |not an MCAP file)", err), err
    # a flip that makes a record's length run past the end reads as a file cut short;
    # every other is a located error (each chunk, the data and the summary have CRCs)
    assert seen["error"] >= 70, seen


def test_the_real_command_says_one_line(recording, tmp_path):
    data, full = recording
    cut, flipped = tmp_path / "cut.mcap", tmp_path / "flipped.mcap"
    cut.write_bytes(data[: len(data) * 2 // 3])
    broken = bytearray(data)
    broken[len(data) // 3] ^= 0x10  # inside a chunk's compressed data
    flipped.write_bytes(broken)
    r = grl("run", PROGRAM, "--inputs", str(cut))
    assert r.returncode == 0 and "Traceback" not in r.stderr
    assert re.fullmatch(rf"note: {re.escape(str(cut))} was cut short \(.+\): .+\n", r.stderr)
    assert r.stdout.splitlines() == full[: len(r.stdout.splitlines())]
    r = grl("run", PROGRAM, "--inputs", str(flipped))
    assert r.returncode == 1 and r.stdout == ""
    assert re.fullmatch(
        rf"error: {re.escape(str(flipped))}: damaged at byte \d+: its chunk cannot be read "
        r"\(.+\)\n",
        r.stderr,
    ), r.stderr


def test_a_recording_whose_host_was_killed(tmp_path):
    """The host killed (SIGKILL): the writer finishes the file at the end of its input,
    without the grl.end record and the cycles the host had not sent yet."""
    import os
    import signal
    import subprocess
    import sys
    import time

    path = tmp_path / "killed.mcap"
    sim = subprocess.Popen(
        [sys.executable, "-m", "grl", "sim", PROGRAM, "--world", "corridor", "--realtime",
         "--seconds", "600", "--record", str(path)],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True,
    )  # fmt: skip
    try:
        end = time.monotonic() + 60
        while not path.exists() and time.monotonic() < end:  # the recording is open
            time.sleep(0.05)
        time.sleep(6)  # some 120 cycles, all but the last batch of them sent to the writer
        os.kill(sim.pid, signal.SIGKILL)
        sim.wait(timeout=30)
        end = time.monotonic() + 30  # the writer, in its own group, finishes the file
        while time.monotonic() < end and not path.read_bytes().endswith(b"\x89MCAP0\r\n"):
            time.sleep(0.1)
    finally:
        try:
            os.killpg(sim.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    r = grl("run", PROGRAM, "--inputs", str(path))
    assert r.returncode == 0, r.stderr
    assert re.fullmatch(
        rf"note: {re.escape(str(path))} was cut short \(it has no grl.end record: its host "
        r"stopped without finishing it\): replaying the \d+ complete cycles it holds\n",
        r.stderr,
    )
    assert len(r.stdout.splitlines()) > 20


test_a_recording_whose_host_was_killed = pytest.mark.slow(test_a_recording_whose_host_was_killed)


def test_the_replay_api_says_the_same(recording, tmp_path):
    from grl import GrlError
    from grl.observe import read_recording

    data, full = recording
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    rec = read_recording(str(cut))
    assert 0 < len(rec.cycles) < len(full) - 1
    assert len(rec.notes) == 1 and rec.notes[0].startswith(f"note: {cut} was cut short (")
    flipped = tmp_path / "flipped.mcap"
    flipped.write_bytes(data[:100] + bytes([data[100] ^ 4]) + data[101:])
    with pytest.raises(
        GrlError, match=rf"^error: {re.escape(str(flipped))}: damaged at byte \d+: "
    ):
        read_recording(str(flipped))
