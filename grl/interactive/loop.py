"""The control loop: cycles in a background thread at a fixed rate while the user types."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

from grl import GrlError


class ControlLoop:
    """Calls `cycle()` (under the runtime's lock) `hz` times a second until paused.

    A cycle that raises a `GrlError` pauses the loop and hands the error to
    `on_error`; `resume()` carries on from the next cycle.
    """

    def __init__(
        self,
        lock,
        cycle: Callable[[], None],
        on_error: Callable[[GrlError], None],
        hz: float = 20.0,
    ) -> None:
        self.lock = lock
        self.cycle = cycle
        self.on_error = on_error
        self.hz = hz
        self.cycles = 0
        self.rate = 0.0
        self.cycle_time = 0.0  # seconds per cycle, smoothed
        self.lateness_max = 0.0
        self.late = 0  # cycles that started more than half a period after their deadline
        self._running = threading.Event()
        self._quit = threading.Event()
        self._thread = threading.Thread(target=self._main, name="grl control loop", daemon=True)
        self._thread.start()

    @property
    def running(self) -> bool:
        return self._running.is_set()

    def resume(self, hz: float | None = None) -> None:
        if hz:
            self.hz = hz
        self._running.set()

    def pause(self) -> None:
        self._running.clear()

    def close(self) -> None:
        self._running.clear()
        self._quit.set()
        self._thread.join(timeout=2.0)

    def _main(self) -> None:
        deadline = None
        window_start, window_cycles = time.perf_counter(), 0
        while not self._quit.is_set():
            if not self._running.wait(0.1):
                deadline = None
                self.rate = 0.0
                window_start, window_cycles = time.perf_counter(), 0
                continue
            period = 1.0 / self.hz
            now = time.perf_counter()
            if deadline is None or now - deadline > 1.0:  # a long pause: no catching up
                deadline = now
            if deadline > now:
                self._quit.wait(deadline - now)
                if self._quit.is_set() or not self._running.is_set():
                    continue
            try:
                with self.lock:
                    # lateness counts the wait for the lock: when the cycle really starts
                    started = time.perf_counter()
                    late = started - deadline
                    self.lateness_max = max(self.lateness_max, late)
                    if late > period / 2:
                        self.late += 1
                    if not self._running.is_set():
                        continue
                    self.cycle()
            except GrlError as e:
                self._running.clear()
                self.on_error(e)
                continue
            except Exception as e:  # a bug must not kill the loop silently
                self._running.clear()
                self.on_error(
                    GrlError(f"internal error in the control loop: {type(e).__name__}: {e}")
                )
                continue
            spent = time.perf_counter() - started
            self.cycle_time = spent if not self.cycles else 0.9 * self.cycle_time + 0.1 * spent
            self.cycles += 1
            deadline += period
            window_cycles += 1
            now = time.perf_counter()
            if now - window_start >= 1.0:
                self.rate = window_cycles / (now - window_start)
                window_start, window_cycles = now, 0
