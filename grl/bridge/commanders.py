"""Two commanders on one robot are a fault (SPEC §10.1): who else publishes on a command
topic, as the transport sees it (`Transport.publishers_of`), and what each side says.

A bridge listens for `LISTEN` seconds before it commands a topic: another commander heard
then makes it refuse to start (unless `--shared`). While it runs it checks every cycle;
a commander that appears later is reported, and the bridge sends zero commands while it
is heard (with `--shared` it goes on commanding). The robot side (`grl robot`) reports
every commander it hears and stops while it hears more than one.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from grl.errors import GrlError

if TYPE_CHECKING:
    from .middleware import Transport

LISTEN = 0.5  # seconds a bridge listens for other commanders before it commands
POLLS = 25  # and at least so many looks, 20 ms apart


class Commanders:
    """The publishers a transport hears on some topics (fully qualified ROS names), and
    which came and went since the last look."""

    def __init__(self, transport: Transport, report: Callable[[str], None]) -> None:
        self.transport = transport
        self.report = report
        self.heard: dict[str, list[str]] = {}  # topic -> the names heard at the last check

    def listen(self, topics: Sequence[str], seconds: float = LISTEN) -> dict[str, list[str]]:
        """Listen to `topics` for up to `seconds`: the publishers heard on each (stops
        early once one is heard). The listen also lasts POLLS looks, so a process that a
        loaded machine does not run for a while still gets its time to hear."""
        for topic in topics:
            self.transport.publishers_of(topic)  # the first call starts listening
        end, looks = time.monotonic() + seconds, 0
        while True:
            found = {t: names for t in topics if (names := self.transport.publishers_of(t))}
            looks += 1
            if found or (time.monotonic() >= end and looks >= POLLS):
                for t in topics:
                    self.heard[t] = found.get(t, [])
                return found
            time.sleep(0.02)

    def check(self, topic: str) -> tuple[list[str], list[str], list[str]]:
        """(every name heard on `topic` now, the new ones, the ones gone) since the last
        check of that topic."""
        now = self.transport.publishers_of(topic)
        before = self.heard.get(topic, [])
        self.heard[topic] = now
        return now, [n for n in now if n not in before], [n for n in before if n not in now]


class BridgeCommanders(Commanders):
    """The other commanders of a bridge's command topics: refused before the first
    command (unless `shared`), then each reported as it comes and goes; `others` keeps
    every one heard in the run, by the topic's key, for the summary."""

    def __init__(self, transport: Transport, report: Callable[[str], None], shared: bool) -> None:
        super().__init__(transport, report)
        self.shared = shared
        self.others: dict[str, list[str]] = {}

    def start(self, topics: dict[str, str]) -> None:
        """Before the first command (`topics`: fully qualified ROS name -> key): another
        commander heard within LISTEN seconds is a refusal to start (unless shared)."""
        for topic, names in self.listen(list(topics)).items():
            if not self.shared:
                raise refusal(topics[topic], names)
            self.others.setdefault(topics[topic], []).extend(names)
            self.report(
                f"{topics[topic]}: another commander already drives the robot: "
                f"{and_list(names)} (--shared: this bridge commands too)"
            )

    def another(self, topic: str, key: str) -> bool:
        """Whether another commander is heard on `topic` now (each reported as it comes
        and goes): unless shared, the bridge then sends zero commands."""
        now, new, gone = self.check(topic)
        for n in new:
            if n not in self.others.setdefault(key, []):
                self.others[key].append(n)
            self.report(
                f"{key}: another commander: {n}: "
                + (
                    "--shared: this bridge commands too"
                    if self.shared
                    else "the robot gets zero commands from this bridge while it commands"
                )
            )
        for n in gone:
            drives = not self.shared and not now
            self.report(f"{key}: {n} is gone" + (": the program drives" if drives else ""))
        return bool(now) and not self.shared


def refusal(key: str, names: Sequence[str]) -> GrlError:
    """Why a bridge does not start commanding `key`."""
    return GrlError(
        f"{key}: another commander already drives the robot: {and_list(names)}; "
        "stop it, or start this bridge with --shared"
    )


def and_list(names: Sequence[str]) -> str:
    names = list(names)
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]
