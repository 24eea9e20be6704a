"""A replay checks which program made the recording: the recording holds the digest and
the text of the program's files (the program and what it includes), and `grl run` refuses
other code unless --any-program is given (then it warns once)."""

from __future__ import annotations

import hashlib
import json
import shutil

import pytest
from observe_helpers import EXAMPLES, grl, read_mcap

from grl.cli import main


def record(program, path, seconds: str = "3") -> None:
    r = grl("sim", str(program), "--seconds", seconds, "--record", str(path))
    assert r.returncode == 0, r.stderr


def replay(capsys, *args: str) -> tuple[int, str, str]:
    status = main(["run", *args])
    out, err = capsys.readouterr()
    return status, out, err


@pytest.fixture
def patrol(tmp_path):
    """patrol.grl and the go-to.grl it includes, copied into a folder of the test's."""
    folder = tmp_path / "robot"
    folder.mkdir()
    for name in ("patrol.grl", "go-to.grl"):
        shutil.copy(EXAMPLES / name, folder / name)
    return folder / "patrol.grl"


def test_the_recording_holds_the_digest_and_text_of_every_file(patrol, tmp_path):
    rec = tmp_path / "patrol.mcap"
    record(patrol, rec)
    meta = read_mcap(rec)["metadata"]
    files = [str(patrol), str(patrol.parent / "go-to.grl")]  # load order: it includes go-to
    assert json.loads(meta["grl"]["files"]) == files
    h = hashlib.sha256()
    for f in files:
        data = open(f, "rb").read()
        h.update(b"%d\n" % len(data) + data)
    assert meta["grl"]["digest"] == "sha256:" + h.hexdigest()
    assert meta["grl.source"] == {f: open(f, encoding="utf-8").read() for f in files}


def test_the_same_program_elsewhere_replays_silently(patrol, tmp_path, capsys):
    rec = tmp_path / "patrol.mcap"
    record(patrol, rec)
    moved = tmp_path / "moved"
    shutil.copytree(patrol.parent, moved)
    status, out, err = replay(capsys, str(moved / "patrol.grl"), "--inputs", str(rec))
    assert (status, err) == (0, "")
    assert len(out.splitlines()) == 1 + 60  # 3 s at 0.05 s a cycle


def test_other_code_with_the_same_inputs_is_refused_unless_asked(tmp_path, capsys):
    program = tmp_path / "wall-follow.grl"
    shutil.copy(EXAMPLES / "wall-follow.grl", program)
    rec = tmp_path / "run.mcap"
    record(program, rec)
    other = tmp_path / "other.grl"  # the same inputs, other code: the common mistake
    other.write_text(program.read_text() + "\n(define-signal spare 1)\n")
    status, out, err = replay(capsys, str(other), "--inputs", str(rec))
    assert (status, out) == (1, "")
    assert err == (
        f"error: {rec} was recorded by {program}, not by {other}; --any-program replays it anyway\n"
    )
    status, out, err = replay(capsys, str(other), "--inputs", str(rec), "--any-program")
    assert status == 0 and len(out.splitlines()) == 1 + 60
    assert err == (
        f"warning: {rec} was recorded by {program}, not by {other}; "
        "replaying it anyway (--any-program)\n"
    )


def test_a_changed_include_is_another_version(patrol, tmp_path, capsys):
    rec = tmp_path / "patrol.mcap"
    record(patrol, rec)
    go_to = patrol.parent / "go-to.grl"
    go_to.write_text(go_to.read_text() + "\n;; tuned\n")
    status, out, err = replay(capsys, str(patrol), "--inputs", str(rec))
    assert (status, out) == (1, "")
    assert err == (
        f"error: {rec} was recorded by another version of {patrol} ({go_to} changed since); "
        "--any-program replays it anyway\n"
    )


def test_a_recording_from_before_digests_replays_with_a_note(patrol, tmp_path, capsys):
    from mcap.reader import make_reader
    from mcap.writer import Writer

    rec, old = tmp_path / "new.mcap", tmp_path / "old.mcap"
    record(patrol, rec)
    with open(rec, "rb") as f, open(old, "wb") as out:  # as grl wrote them before
        reader = make_reader(f)
        w = Writer(out)
        w.start()
        summary = reader.get_summary()
        schemas = {
            i: w.register_schema(s.name, s.encoding, s.data) for i, s in summary.schemas.items()
        }
        channels = {
            i: w.register_channel(c.topic, c.message_encoding, schemas.get(c.schema_id, 0))
            for i, c in summary.channels.items()
        }
        for m in reader.iter_metadata():
            if m.name == "grl":
                meta = {k: v for k, v in m.metadata.items() if k not in ("digest", "files")}
                meta["sha256"] = hashlib.sha256(patrol.read_bytes()).hexdigest()
                w.add_metadata("grl", meta)
            elif m.name == "grl.end":
                w.add_metadata(m.name, dict(m.metadata))
        for _, channel, message in reader.iter_messages(log_time_order=True):
            w.add_message(
                channels[channel.id], message.log_time, message.data, message.publish_time
            )
        w.finish()
    status, out, err = replay(capsys, str(patrol), "--inputs", str(old))
    assert status == 0 and len(out.splitlines()) == 1 + 60
    assert err == (
        f"note: {old} does not say which program made it (it was recorded before "
        "recordings held their program's digest): not checked\n"
    )


def test_the_recording_gives_back_the_program_that_made_it(patrol, tmp_path):
    from grl.observe import read_recording

    rec = tmp_path / "patrol.mcap"
    record(patrol, rec)
    go_to = patrol.parent / "go-to.grl"
    source = read_recording(str(rec)).source
    assert source == [(str(patrol), patrol.read_text()), (str(go_to), go_to.read_text())]


def test_any_program_needs_an_mcap_recording(capsys):
    status, out, err = replay(capsys, str(EXAMPLES / "wall-follow.grl"), "--any-program")
    assert (status, out) == (1, "")
    assert err == "error: --any-program is for replaying an MCAP recording (--inputs FILE.mcap)\n"
