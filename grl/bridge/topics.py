"""One subscribed topic of a Bridge: the inputs it carries, its messages as they come
(good, malformed, or with no valid reading), and whether it is stale (SPEC §10.1: the
robot then gets zero commands)."""

from __future__ import annotations

import time
from collections.abc import Callable

from grl.errors import GrlError

from . import messages
from .conversions import NoReading
from .convert import InputReader
from .middleware import Subscriber


class Topic:
    """One subscribed topic: its readers, when it last brought a good message."""

    def __init__(self, topic: str, msgtype: str, stale_ms: float) -> None:
        self.topic = topic
        self.msgtype = msgtype
        self.stale_s = stale_ms / 1000.0
        self.readers: list[InputReader] = []
        self.last: float | None = None  # time.monotonic() of the last good message
        self.messages = 0
        self.malformed = 0
        self.failed = 0  # messages with no valid reading (a failed sensor)
        self.failing = False  # the last message had no valid reading
        self.stale = False
        self.stale_times = 0
        self.stale_why = "messages"  # what the robot waits for while the topic is stale
        self.subscriber: Subscriber | None = None

    def receive(self, data: bytes, report: Callable[[str], None]) -> dict[str, object] | None:
        """The inputs' values from one message's CDR bytes, or None for a message that
        brings none (counted; the first malformed one reported)."""
        try:
            message = messages.decode(data, self.msgtype)
            values = {r.map.name: r.value(message) for r in self.readers}
        except NoReading:  # a failed sensor: the input is not refreshed, so it goes stale
            self.failed += 1
            self.failing = True
            return None
        except Exception as e:  # nothing a peer sends may stop the bridge
            self.malformed += 1
            if self.malformed == 1:
                why = e.sentence() if isinstance(e, GrlError) else f"{type(e).__name__}: {e}"
                report(f"a malformed message, not used ({why}); further ones are counted")
            return None
        self.last = time.monotonic()
        self.failing = False
        self.messages += 1
        return values

    def check(self, now: float, started: float, report: Callable[[str], None]) -> bool:
        """Whether the topic has no fresh message (none yet since `started`, or none for
        its stale_ms); reports once when it goes stale, and once when it is back."""
        age = now - (self.last if self.last is not None else started)
        if age > self.stale_s and not self.stale:
            self.stale = True
            self.stale_times += 1
            if self.failing:
                what = "valid readings"
                why = (
                    f"no valid reading for {self.stale_s * 1000:g} ms "
                    f"(a failed sensor: {self.failed} messages with none)"
                )
            else:
                what = "messages"
                why = (
                    "no message yet"
                    if self.last is None
                    else f"no message for {self.stale_s * 1000:g} ms"
                )
            self.stale_why = what
            report(f"{why}: the robot gets zero commands until {what} come")
        elif self.stale and self.last is not None and age <= self.stale_s:
            self.stale = False
            report(f"{self.stale_why} again: the program drives")
        return self.last is None or age > self.stale_s

    def quiet(self, now: float) -> bool:
        """No fresh message now: the topic holds the robot at zero (the status line)."""
        return self.last is None or now - self.last > self.stale_s

    def summary(self, name: str) -> str:
        return (
            f"{name}: {self.messages} messages, {self.malformed} malformed, "
            f"{self.failed} with no valid reading, stale {self.stale_times} times"
        )
