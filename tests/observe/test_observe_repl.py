"""`grl repl --sim --foxglove`: watching while redefining, through the REPL's session."""

from __future__ import annotations

import json
import struct

import pytest
from observe_helpers import EXAMPLES

websockets = pytest.importorskip("websockets", reason="the test extra: pip install 'grl[test]'")
from websockets.sync.client import connect  # noqa: E402

from grl.interactive import Session  # noqa: E402


def test_a_watched_signal_and_a_redefinition_reach_the_viewer():
    lines: list[str] = []
    s = Session(
        str(EXAMPLES / "patrol.grl"),
        "arena",
        20.0,
        write=lines.append,
        run=False,
        foxglove=("127.0.0.1", 0),
    )
    try:
        url = next(line.split(" ", 1)[1] for line in lines if line.startswith("foxglove: "))
        s.handle(",step 1")
        s.handle(",watch visited")
        s.handle(",step 1")  # the watched signal's channel exists from this cycle on
        with connect(url, subprotocols=["foxglove.sdk.v1"], open_timeout=30) as ws:
            assert json.loads(ws.recv(timeout=30))["op"] == "serverInfo"
            chans: dict[str, dict] = {}
            while not {"/grl/signals/visited", "/grl/log", "/grl/pose"} <= chans.keys():
                msg = json.loads(ws.recv(timeout=30))
                chans.update({c["topic"]: c for c in msg.get("channels", [])})
            ws.send(
                json.dumps(
                    {
                        "op": "subscribe",
                        "subscriptions": [
                            {"id": 1, "channelId": chans["/grl/signals/visited"]["id"]},
                            {"id": 2, "channelId": chans["/grl/log"]["id"]},
                        ],
                    }
                )
            )
            sub, first = _frame(ws)
            while sub != 1:  # the log's last line may come first
                sub, first = _frame(ws)
            # the last message again, for a viewer that came late
            assert json.loads(first) == {"cycle": 1, "time": 0.05, "value": 0}
            s.handle("(define-register visited 100)")
            s.handle(",step 2")
            seen_log, values = [], []
            while len(values) < 2 or not seen_log:
                sub, data = _frame(ws)
                (values if sub == 1 else seen_log).append(data)
            assert any(b"redefined visited" in d for d in seen_log)
            assert [json.loads(v)["cycle"] for v in values[-2:]] == [2, 3]
    finally:
        s.close()


def _frame(ws) -> tuple[int, bytes]:
    while True:
        frame = ws.recv(timeout=30)
        if isinstance(frame, bytes) and frame[0] == 1:
            return struct.unpack_from("<I", frame, 1)[0], frame[13:]
