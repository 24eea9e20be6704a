"""The pace of a real-time run, as a status line tells it: how many cycles went out in
the last second and the worst lateness among them (a host's `--status`)."""

from __future__ import annotations

from collections import deque

WINDOW = 1.0  # seconds a status line looks back


class Pace:
    """When each cycle went out and how late it was on its deadline."""

    def __init__(self) -> None:
        self.cycles: deque[tuple[float, float]] = deque(maxlen=1000)  # (when, lateness)
        self.first: float | None = None  # when the run's cycle 0 went out (on_time)
        self.count = 0  # cycles on_time has been told since then

    def add(self, now: float, late: float) -> None:
        """A cycle that went out at `now`, `late` seconds after its deadline (0 if early)."""
        self.cycles.append((now, max(0.0, late)))

    def on_time(self, now: float, hz: float) -> None:
        """A cycle of a run whose cycle k is due k periods after its first one (as
        Runtime.run schedules them): it went out at `now`."""
        if self.first is None:
            self.first, self.count = now, 0
        self.add(now, now - (self.first + self.count / hz))
        self.count += 1

    def text(self, now: float, since: float | None) -> str:
        """`20.0 Hz, late 1.2 ms`: the rate over the last second (or since `since`, the run's
        start, if that is nearer; None: nothing ran yet) and the worst lateness in it."""
        recent = [late for when, late in self.cycles if now - when <= WINDOW]
        span = min(WINDOW, now - since) if since is not None else 0.0
        rate = len(recent) / span if span > 0 else 0.0
        return f"{rate:.1f} Hz, late {max(recent, default=0.0) * 1000:.1f} ms"
