"""Helpers of the observe tests: the CLI in process, MCAP read with `mcap`. (A
module of its own, not conftest.py: another folder's conftest has the same module
name, so `from conftest import` would find whichever came first.)"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

from cli_in_process import CLIResult, run_grl_in_process

EXAMPLES = Path(__file__).resolve().parent.parent.parent / "examples"


def grl(*args: str) -> CLIResult:
    """`grl ARGS` in this process (tests/cli_in_process.py): fixtures of a whole module
    (tests/observe/test_observe_broken.py's recording) use it too, so it is no fixture."""
    return run_grl_in_process([str(a) for a in args])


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


def free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Group:
    """A `grl` command in a session (process group) of its own, as a shell starts a job:
    `interrupt()` signals the whole group, as a terminal's Ctrl-C does, so the recording's
    writer process gets the signal too. Its output is collected as it comes."""

    def __init__(self, *args: str, stdin: str | None = None) -> None:
        import threading

        self.args = args
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "grl", *args],
            cwd=EXAMPLES.parent,
            stdin=subprocess.PIPE if stdin is not None else subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            start_new_session=True,
        )
        self.pgid = os.getpgid(self.proc.pid)
        self.out: list[str] = []
        self.err: list[str] = []
        self._readers = [
            threading.Thread(target=self._read, args=(s, into), daemon=True)
            for s, into in ((self.proc.stdout, self.out), (self.proc.stderr, self.err))
        ]
        for t in self._readers:
            t.start()
        if stdin is not None:  # written, and left open: the session waits for more
            self.proc.stdin.write(stdin)
            self.proc.stdin.flush()

    @staticmethod
    def _read(stream, into: list[str]) -> None:
        for line in stream:
            into.append(line)

    def wait_for(self, text: str, timeout: float = 60.0) -> None:
        """Until `text` appears on standard output or error (fails after `timeout`)."""
        import time

        end = time.monotonic() + timeout
        while text not in self.stdout + self.stderr:
            if time.monotonic() > end or self.proc.poll() is not None:
                raise AssertionError(
                    f"grl {' '.join(self.args)} never printed {text!r}; "
                    f"stdout {self.stdout!r} stderr {self.stderr!r}"
                )
            time.sleep(0.05)

    def interrupt(self, signum: int = signal.SIGINT, timeout: float = 60.0) -> int:
        """Signal the whole process group; the command's exit status."""
        os.killpg(self.pgid, signum)
        try:
            rc = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.kill()
            raise AssertionError(
                f"grl {' '.join(self.args)} did not end in {timeout} s after the signal; "
                f"stdout {self.stdout!r} stderr {self.stderr!r}"
            ) from None
        for t in self._readers:
            t.join(timeout=10)
        return rc

    def kill(self) -> None:
        """Kill whatever of the group is left (the test is over)."""
        try:
            os.killpg(self.pgid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self.proc.wait(timeout=10)

    @property
    def stdout(self) -> str:
        return "".join(self.out)

    @property
    def stderr(self) -> str:
        return "".join(self.err)
