"""Helpers of the observe tests: the CLI as a subprocess, MCAP read with `mcap`. (A
module of its own, not conftest.py: another folder's conftest has the same module
name, so `from conftest import` would find whichever came first.)"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parent.parent.parent / "examples"


def grl(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "grl", *args], capture_output=True, text=True, timeout=timeout
    )


def read_mcap(path: Path) -> dict:
    """Everything of a recording, read with the reference reader (not grl's code):
    channels {topic: (schema name, schema encoding, schema text, message encoding)}
    (a protobuf schema is binary: its text is only for JSON schemas),
    messages {topic: [(log_time, data)]}, metadata {name: dict}."""
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        channels = {}
        for c in summary.channels.values():
            s = summary.schemas.get(c.schema_id)
            channels[c.topic] = (
                s.name,
                s.encoding,
                s.data.decode("utf-8", "replace"),
                c.message_encoding,
            )
        messages: dict[str, list] = {}
        for _, channel, message in reader.iter_messages(log_time_order=True):
            messages.setdefault(channel.topic, []).append((message.log_time, message.data))
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    return {"channels": channels, "messages": messages, "metadata": metadata}


def values(recording: dict, topic: str) -> list[dict]:
    """The JSON messages of one channel, in order."""
    return [json.loads(data) for _, data in recording["messages"][topic]]
