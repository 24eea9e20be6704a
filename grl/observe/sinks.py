"""Where the channels go: an MCAP file, a Foxglove WebSocket server, or both.

The file is written by a process of its own; the server has a foxglove Context of
its own, so a message re-sent to a viewer that has just subscribed (the latched
world, the current state) never lands in the recording. foxglove-sdk is imported
only when a sink is asked for.
"""

from __future__ import annotations

import io
import json
import os
import pickle
import select
import sys
import threading
import time
from collections.abc import Mapping
from typing import Protocol

from grl.errors import GrlError

DEFAULT_PORT = 8765
BACKLOG = 1 << 16
"""Messages buffered per viewer: a viewer that keeps up gets every cycle of a fast run;
one that stops reading loses the oldest messages (the loop never waits for it)."""


PIPE_SIZE = 1 << 20  # bytes the pipe to a recording's writer holds: some 3,000 cycles

DRAIN = 0.5  # seconds a server stays up after the run, so the last messages get out
LATCH_TICK = 0.02  # seconds between the latch's looks at the channels' subscribers
SCENE_EVERY = 2.0  # seconds between resends of a scene to its viewers
STATE_KINDS = ("scene",)  # channels whose message a viewer replaces, not appends


def foxglove_module():
    """foxglove-sdk, or the one-line error that says how to install it."""
    try:
        import foxglove
    except ImportError:
        raise GrlError(
            "the live view and MCAP recording need foxglove-sdk: pip install 'grl[observe]'"
        ) from None
    return foxglove


def parse_address(text: str) -> tuple[str, int]:
    """`[HOST:]PORT` as (host, port); loopback unless a host is named."""
    host, _, port = text.rpartition(":")
    try:
        n = int(port)
    except ValueError:
        raise ValueError(f"not a port: {port!r} (give [HOST:]PORT, such as 8765)") from None
    if not 0 <= n <= 65535:
        raise ValueError(f"a port is 0 to 65535, not {n}")
    return (host.strip("[]") or "127.0.0.1"), n


# The writer process imports this grl, not a folder named grl in the host's working folder
# (a notebook's, say): that folder stays on its path for the modules of the host's own
# channel kinds (docs/observe.md), but the package is bound first from where this one is.
_HOME = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
_WRITER = (
    "import sys; sys.path.insert(0, {home!r}); import grl; sys.path.remove({home!r}); "
    "from grl.observe.writer import main; sys.exit(main())"
)


def pickled(batch: list) -> memoryview:
    """A batch for the writer, pickled without pickle's memo (which costs the loop half
    the time and finds nothing to share in a batch: its numbers and tuples are new each
    cycle); one that refers to itself (a host's payload may) is pickled with it."""
    out = io.BytesIO()
    pickler = pickle.Pickler(out, protocol=pickle.HIGHEST_PROTOCOL)
    pickler.fast = True
    try:
        pickler.dump(batch)
        return out.getbuffer()
    except ValueError:  # "can't pickle cyclic objects"
        return memoryview(pickle.dumps(batch, protocol=pickle.HIGHEST_PROTOCOL))


class FileSink:
    """An MCAP file, written by a process of its own (grl/observe/writer.py) from the
    payloads the control loop gathers, sent in pickled batches on a pipe that never
    makes the loop wait: what the pipe does not take yet waits in `pending` (the pipe
    is made 1 MiB where the system lets it) and goes at the next flush."""

    BATCH = 256  # payloads per batch sent: the writer is never far behind, nor the close

    def __init__(self, path: str, metadata: dict[str, str]) -> None:
        import subprocess

        foxglove_module()  # the clear error here, not in the writer
        self.path = path
        self.batch: list[tuple] = []
        self.pending = bytearray()
        self.writer_cpu: float | None = None  # the writer's CPU seconds, told at the close
        # a process group of its own: a terminal's Ctrl-C (sent to the foreground group)
        # reaches the host, which finishes the file, and not the writer (docs/observe.md)
        self.process = subprocess.Popen(
            [sys.executable, "-c", _WRITER.format(home=_HOME)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            process_group=0,
        )
        stdin, stdout = self.process.stdin, self.process.stdout
        if stdin is None or stdout is None:  # never: both are pipes
            raise GrlError(f"cannot start the writer of {path}")
        self._stdin, self._stdout = stdin, stdout
        self._fd = stdin.fileno()
        self._send([("start", path, metadata)])
        self._write(block=True)
        answer = self._answer()
        if "error" in answer:
            self.process.wait()
            raise GrlError(f"cannot write {path}: {answer['error']}")
        try:
            import fcntl

            fcntl.fcntl(self._fd, fcntl.F_SETPIPE_SZ, PIPE_SIZE)
        except (ImportError, AttributeError, OSError):
            pass  # the system's size: more waits in `pending`
        try:
            os.set_blocking(self._fd, False)
            self._blocking = False
        except OSError:  # a system whose pipes cannot: the loop waits while the writer is behind
            self._blocking = True

    def _send(self, batch: list) -> None:
        from .writer import HEADER

        data = pickled(batch)
        self.pending += HEADER.pack(len(data))
        self.pending += data

    def _write(self, block: bool = False) -> None:
        """Give the pipe what it takes now (everything, if `block`)."""
        while self.pending:
            try:
                n = os.write(self._fd, self.pending)
            except BlockingIOError:
                if not block:
                    return
                select.select([], [self._fd], [])
                continue
            except OSError:
                raise GrlError(f"the writer of {self.path} stopped") from None
            del self.pending[:n]

    def _answer(self) -> dict:
        line = self._stdout.readline()
        try:
            return json.loads(line)
        except ValueError:
            return {"error": "its writer process failed"}

    def add(self, item: tuple) -> None:
        self.batch.append(item)
        if len(self.batch) >= self.BATCH:
            self.flush()

    def flush(self) -> None:
        if self.batch:  # the list stays: topics append to it
            self._send(self.batch)
            self.batch.clear()
        self._write(block=self._blocking)

    def close(self, metadata: dict[str, str] | None = None) -> None:
        """Finish the file: everything sent is written before this returns."""
        if self.process.poll() is not None:
            return
        self.add(("end", metadata or {}))
        if self.batch:
            self._send(self.batch)
            self.batch.clear()
        self._write(block=True)
        self._stdin.close()
        answer = self._answer()
        self.writer_cpu = answer.get("cpu")  # from its start-up's end to the file's
        # a writer that said "closed" is exiting: wait for it without Popen's polling
        self.process.wait(timeout=None if "closed" in answer else 30)
        if "closed" not in answer:
            raise GrlError(f"the recording {self.path} could not be finished")


class Latched(Protocol):
    """What the server's latch needs of a channel (observer.Topic): its kind, its last
    payload, the count of messages sent to viewers, and a resend of the last one."""

    kind: str
    sent: int
    last: tuple | None
    live: object

    def resend(self) -> None: ...


class ServerSink:
    """A Foxglove WebSocket server, and the latch that gives a viewer subscribing to a
    quiet channel its last message, once.

    `topics` maps each topic to its channel (observer.Topic: `live`, `last`, `resend()`,
    `kind` and `sent`, the count of its messages that went out to a viewer); `lock` is
    held by each send and by the latch's look and resend, so nothing goes out between
    the two.

    The latch takes no callback from the server: foxglove calls a Python listener for
    every subscribe and unsubscribe a client sends, and its stop waits until a client
    sending them without end is quiet, which may be never. Instead the latch looks at
    each channel every LATCH_TICK seconds: one that had no subscriber and has one now
    gets its last message again, unless a newer one went out since the last look (the
    new subscriber has that). A message goes to all of a channel's subscribers (foxglove
    sends to no single one), so one subscribing beside others gets the next message, not
    a resend that the others would get twice; a scene (the world, the path so far),
    which a viewer replaces rather than appends, is resent every SCENE_EVERY seconds
    for such a viewer."""

    def __init__(self, host: str, port: int, topics: Mapping[str, Latched]) -> None:
        fg = foxglove_module()
        self.context = fg.Context()
        self.subscribed = threading.Event()
        self.topics = topics
        self.lock = threading.RLock()
        self._looked: dict[Latched, tuple[bool, int]] = {}  # topic -> (had sinks, sent) then
        self._scenes_at = 0.0
        self._stop = threading.Event()
        try:
            self.server = fg.start_server(
                name="grl",
                host=host,
                port=port,
                context=self.context,
                message_backlog_size=BACKLOG,
            )
        except Exception as e:
            raise GrlError(f"cannot serve the live view on {host}:{port}: {e}") from None
        self.host = host
        self.port = self.server.port
        self._latch = threading.Thread(target=self._latching, name="grl latch", daemon=True)
        self._latch.start()

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"ws://{host}:{self.port}"

    def _latching(self) -> None:
        while not self._stop.wait(LATCH_TICK):
            with self.lock:
                self._look()

    def _look(self) -> None:
        now = time.monotonic()
        scenes = now - self._scenes_at >= SCENE_EVERY
        if scenes:
            self._scenes_at = now
        looked = {}
        for t in list(self.topics.values()):
            live = getattr(t, "live", None)
            if live is None:
                continue
            has = live.has_sinks()
            had, sent = self._looked.get(t, (False, 0))
            if has:
                self.subscribed.set()
                new = not had and t.sent == sent  # nothing went out to it since it came
                again = scenes and t.kind in STATE_KINDS
                if t.last is not None and (new or again):
                    t.resend()
                    t.sent += 1
            looked[t] = (has, t.sent)
        self._looked = looked

    def wait_for_viewer(self, settle: float = 0.5) -> None:
        """Block until a viewer subscribes to something, then a moment more so the rest
        of its subscriptions arrive (a viewer subscribes panel by panel)."""
        while not self.subscribed.wait(0.2):
            pass
        time.sleep(settle)

    def close(self) -> None:
        """Stop the latch, let the last cycles' messages reach the viewers, stop the
        server."""
        self._stop.set()
        self._latch.join(timeout=5)
        if self.subscribed.is_set():
            time.sleep(DRAIN)
        self.server.stop()
