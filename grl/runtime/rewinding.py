"""Runtime's history: keeping the last cycles (`keep_history`) and going back to one
(`rewind`). A part of `Runtime` (its base class), in a module of its own: what it reads
of the runtime is declared here."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, cast

from grl.compiler.generate import StepFunction
from grl.compiler.network import Node
from grl.errors import GrlError

from .history import History, cycles_for
from .install import carried_state

if TYPE_CHECKING:
    from .runtime import Runtime


class Rewinding:
    """`keep_history` and `rewind`, for Runtime (grl/runtime/runtime.py)."""

    # what these read and write of the runtime (Runtime.__init__ sets them)
    dt: float
    lock: Any
    cycle: int
    time: float
    history: History | None
    _step: StepFunction
    _state_vec: list[Any]
    _input_vec: list[Any]
    _inputs_changed: list[bool]
    _input_nodes: list[Node]
    _inputs: dict[str, object]
    _values: tuple[Any, ...] | None
    _values_roots: dict[str, object]
    _clock: tuple[float, float, int] | None
    _time_base: tuple[float, int]

    def _sim_time_at(self, cycle: int) -> float:
        t0, c0 = self._time_base
        return t0 + (cycle - c0) * self.dt if c0 else cycle * self.dt

    def keep_history(self, seconds: float | None = 60.0, hz: float | None = None) -> History | None:
        """Keep the last `seconds` of cycles (at `hz` cycles a second, default 1/dt) in
        `history`, to compute any of their values again and to rewind to; None stops."""
        with self.lock:
            if seconds is None:
                self.history = None
            else:
                self.history = History(cycles_for(seconds, self.dt, hz), cast("Runtime", self))
        return self.history

    def rewind(self, cycles: int) -> int:
        """Put the program back to how it was `cycles` cycles ago, before the cycle it
        then ran: its state, inputs, clocks and cycle count; that cycle is the next to
        run, and the history after it is dropped. Returns that cycle's number. Across a
        redefinition the running program gets that cycle's state as a redefinition
        carries state (by slot key), and its inputs by name."""
        history = self.history
        if history is None:
            raise GrlError("no history is kept (keep_history starts one)")
        if cycles < 1:
            raise GrlError(f"rewind by at least one cycle, not {cycles}")
        with self.lock:
            target = self.cycle - cycles
            span = history.span()
            if span is None or target < span[0]:
                raise GrlError(
                    f"cannot rewind {_cycles(cycles)} to cycle {target}: the history keeps "
                    f"{history.describe_span()}"
                )
            frame = history.frame(target)
            self._state_vec, _ = carried_state(frame.step, self._step, None, list(frame.state), {})
            recorded = dict(zip((n.label for n in frame.step.network.inputs), frame.inputs))
            for i, node in enumerate(self._input_nodes):
                v = recorded.get(node.label, self._input_vec[i])
                self._input_vec[i] = self._inputs[node.label] = v
            self._inputs_changed[0] = True
            self.cycle = target
            if self._sim_time_at(target) != frame.time:  # the next cycle runs at its time
                self._time_base = (frame.time, target)
            self._values, self._clock, self.time = None, None, frame.time - frame.dt
            if target > span[0]:  # what the cycle before computed, as value() shows it
                prev, self._values = history.values(target - 1)
                self._values_roots = prev.step.roots
                self._clock = (prev.time, prev.dt, prev.cycle)
                self.time = prev.time
            history.drop_after(target)
        return target


def _cycles(n: int) -> str:
    return f"{n} cycle" if n == 1 else f"{n} cycles"
