"""Who else publishes on a key: the zenoh-bridge transport's `publishers_of`, for the
two-commanders fault (SPEC §10.1).

A grl session names itself on every sample it publishes (a small attachment,
`grl-publisher NAME`), and hears the others through one subscriber per watched key that
takes remote samples only (`allowed_origin=Locality.REMOTE`): whatever arrives there was
published by another session. A sample without grl's attachment comes from a publisher
that does not name itself (a ROS 2 node behind zenoh-bridge-ros2dds, a teleop); all such
are one name, as Zenoh does not say which session sent a sample. A publisher is present
while it has published within `WINDOW` seconds: a little more than the half second
after which a base such as a TurtleBot stops on a silent command, so that a commander
on a loaded machine, late by a few cycles, does not seem to come and go.
"""

from __future__ import annotations

import os
import socket
import threading
import time
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import zenoh

WINDOW = 1.0  # seconds: a publisher heard within this is present
PREFIX = b"grl-publisher "
UNNAMED = "a publisher that does not name itself (not grl)"


def identity(session: zenoh.Session) -> str:
    """This process's name on the wire: `grl pid 4242 on host (zenoh 1a2b3c4d)`."""
    return f"grl pid {os.getpid()} on {socket.gethostname()} (zenoh {str(session.zid())[:8]})"


def sender(attachment: zenoh.ZBytes | None) -> str:
    """The name a sample's attachment carries, or UNNAMED."""
    if attachment is None:
        return UNNAMED
    data = bytes(attachment.to_bytes())
    if not data.startswith(PREFIX):
        return UNNAMED
    return data[len(PREFIX) :].decode("utf-8", "replace") or UNNAMED


class Presence:
    """The other publishers heard on keys of one Zenoh session."""

    def __init__(self, session: zenoh.Session, window: float = WINDOW) -> None:
        self.session = session
        self.window = window
        self.name = identity(session)
        self.attachment = PREFIX + self.name.encode("utf-8")
        self._heard: dict[str, dict[str, float]] = {}  # key -> name -> when last heard
        self._watchers: dict[str, zenoh.Subscriber] = {}
        self._lock = threading.Lock()

    def publishers_of(self, key: str) -> list[str]:
        """The names of the other publishers heard on `key` within the window, in the
        order first heard. The first call for a key starts listening to it, so it says
        nothing yet: call it again after a moment (a bridge listens before commanding)."""
        if key not in self._watchers:
            import zenoh

            with self._lock:
                self._heard[key] = {}

            def hear(sample: zenoh.Sample, key: str = key) -> None:
                self._hear(key, sample)

            self._watchers[key] = self.session.declare_subscriber(
                key, hear, allowed_origin=zenoh.Locality.REMOTE
            )
            return []
        now = time.monotonic()
        with self._lock:
            return [n for n, when in self._heard[key].items() if now - when <= self.window]

    def _hear(self, key: str, sample: zenoh.Sample) -> None:
        name = sender(sample.attachment)
        with self._lock:
            self._heard[key][name] = time.monotonic()

    def close(self) -> None:
        for w in self._watchers.values():
            try:
                w.undeclare()
            except Exception:  # closing: nothing left to tell
                pass
        self._watchers.clear()
