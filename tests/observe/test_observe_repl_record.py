"""`,record FILE.mcap` and `,record stop` in the REPL's session (and so in a notebook):
every cycle between them in the file, a redefinition in its log, read back with `mcap`."""

from __future__ import annotations

import json

from observe_helpers import EXAMPLES, read_mcap, values

from grl.interactive import Session


def session(lines: list[str]) -> Session:
    return Session(str(EXAMPLES / "wall-follow.grl"), "corridor", write=lines.append, run=False)


def test_record_and_stop_keep_every_cycle_between_them(tmp_path):
    path = tmp_path / "s.mcap"
    lines: list[str] = []
    s = session(lines)
    try:
        s.handle(",step 4")  # before the recording: not in it
        s.handle(f",record {path}")
        s.handle(",watch front")
        s.handle(",step 5")
        s.handle("(define-signal front 99)")
        s.handle(",step 5")
        s.handle(",record")
        s.handle(",record stop")
        s.handle(",step 2")  # after it: not in it
    finally:
        s.close()
    assert f"recording to {path}" in lines
    assert lines.count(f"recording to {path}") == 2  # started, and asked
    assert f"recorded to {path} until cycle 14" in lines
    rec = read_mcap(path)
    assert [m["cycle"] for m in values(rec, "/grl/outputs/base")] == list(range(4, 14))
    front = values(rec, "/grl/signals/front")
    assert [m["value"] for m in front if m["cycle"] >= 9] == [99] * 5
    log = [json.loads(d) if d[:1] == b"{" else d for _, d in rec["messages"]["/grl/log"]]
    assert any(b"front" in d for d in log if isinstance(d, bytes))  # the redefinition
    assert rec["metadata"]["grl.end"] == {"cycles": "14"}
    assert rec["metadata"]["grl"]["program"] == str(EXAMPLES / "wall-follow.grl")


def test_record_mistakes_are_told(tmp_path):
    lines: list[str] = []
    s = session(lines)
    try:
        s.handle(",record stop")
        s.handle(f",record {tmp_path / 'a.mcap'}")
        s.handle(f",record {tmp_path / 'b.mcap'}")
        s.handle(",record a.csv")
        s.handle(",reset")  # a fresh runtime is another run: the recording is finished
        s.handle(",record")
    finally:
        s.close()
    assert "error: not recording (,record FILE.mcap starts)" in lines
    assert f"error: already recording to {tmp_path / 'a.mcap'} (,record stop finishes it)" in lines
    assert "error: usage: ,record FILE.mcap  or  ,record stop" in lines
    assert f"recorded to {tmp_path / 'a.mcap'} until cycle 0" in lines
    assert lines[-1] == "not recording"
    assert not (tmp_path / "b.mcap").exists()
