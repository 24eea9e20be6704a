"""The Runtime: the embedding API a host (CLI, simulator, REPL, a test) drives.

    rt = Runtime(dt=0.01)
    rt.load("robot.grl")             # one transaction: evaluate, link, install
    rt.set_input("sonar", readings)
    rt.step()                        # one cycle (SPEC §7)
    rt.value("front")                # what a signal was in the last cycle
    rt.eval("(define-signal b 10)")  # a redefinition: takes effect at the next cycle

Every `load` and `eval` is a transaction: if the new network does not link, every
signal-table change it made is undone, the previous step function stays, and the
error is raised. A cycle that raises commits nothing and is retried by the next step.
"""

from __future__ import annotations

import linecache
import logging
import threading
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

from grl.compiler.change import Change
from grl.compiler.generate import StepFunction, generate
from grl.compiler.incremental import Linker
from grl.errors import GrlError, InputError, ProgramExit
from grl.runtime.bindings import check_bindings
from grl.scheme import Interpreter, SchemeExit
from grl.signals.forms import install
from grl.signals.library import install_libraries
from grl.signals.machine import machines
from grl.signals.table import SignalTable

from .cycles import callback_error, cycle_error, log_raised, motor_fault, run_loop
from .elements import by_role, callee_registers, request_writes, slot_of
from .history import Frame, History
from .install import carried_inputs, carried_state, describe_definitions, redescribed
from .overrun import Overrun, Overruns, Pace
from .records import Definition, Trace
from .relinking import new_step_function
from .rewinding import Rewinding
from .values import (
    check_input,
    count,
    did_you_mean,
    finite,
    flat_roots,
    positive,
    root_value,
    zero,
)
from .why import Arbitration, arbitrations

log = logging.getLogger("grl")
"""Run-time events a host may route: redefinitions and rejections (INFO), host
starts and stops (INFO), failed cycles and motor faults (WARNING); plan starts and
stops inside the program at DEBUG, only while DEBUG is on for this logger."""


class Runtime(Rewinding):
    """A GRL program: its Scheme environment, signal table, step function and clock."""

    def __init__(self, dt: float = 0.01, backend: str = "python") -> None:
        self.dt = positive("dt", dt)
        if backend not in ("python", "c"):
            raise ValueError(f'backend must be "python" or "c", not {backend!r}')
        self.backend = backend  # "c": each step function runs compiled (docs/c-backend.md)
        self._native: Any = None  # the C back end (grl/backends/c/native.py's Backend)
        # set whenever _input_vec changes: the C back end loads its inputs struct then only
        self._inputs_changed = [True]
        if backend == "c":  # a GrlError here without a C compiler
            from grl.backends.c.native import Backend

            self._native = Backend(self._inputs_changed)
        # held by every cycle, by the install at the end of a transaction and by host
        # start/stop, so a host thread stepping the program (the REPL's control loop)
        # never sees half a redefinition; a transaction's evaluation runs without it
        self.lock = threading.RLock()
        self._transactions = threading.RLock()  # one load/eval at a time
        self.interp = Interpreter()
        self.table = SignalTable()
        self.clocks = install(self.interp, self.table)
        install_libraries(self.interp, self.table)  # behaviors, actions and plans
        self.cycle = 0
        self.time = 0.0
        self._time_base = (0.0, 0)  # (time, cycle) simulated time counts from
        self._inputs: dict[str, object] = {}
        # a relink's committed values by slot key: (value, the slot's initial value)
        self._state: dict[tuple[Any, ...], tuple[Any, Any]] = {}
        self._state_vec: list[Any] = []  # the committed state, a value per slot
        self._values: tuple[Any, ...] | None = None
        self._values_roots: dict[str, object] = {}
        self._clock: tuple[float, float, int] | None = None  # the last cycle's, as CLOCKS
        self._outputs: dict[str, list[Callable[[object], object]]] = {}
        self._definitions: list[Definition] = []
        self._definition_at: dict[str, int] = {}
        self._sources: dict[str, Callable[[], object]] = {}
        self._traces: list[Trace] = []
        self._relinked: list[Callable[[Runtime], None]] = []
        self.finite: set[str] = set()  # outputs that drive a robot (require_finite)
        self._finite_roots: list[tuple[str, int]] = []
        self._accepted: set[str] = set()  # allow_change: for the next transaction only
        self.generation = 0  # counts installed step functions: a host sees a relink
        self.changed: list[str] = []  # what the last accepted load/eval (re)defined
        self._linker: Linker | None = None  # the running network's (relink reuses it)
        self.hz: float | None = None  # the real-time rate a host runs the cycles at
        self.overruns = Overruns()
        self.overrun_callbacks: list[Callable[[Overrun], None]] = []  # on_overrun's
        self._one_cycle: Callable[[float, float], None] = self._run_cycle  # or a Pace
        self.history: History | None = None  # keep_history: the last cycles, to go back to
        self._link()

    # --- definitions ---------------------------------------------------------------

    def load(self, path: str) -> object:
        """Evaluate the file at `path` as one transaction; the last form's value."""
        return self._transaction(lambda: self.interp.load(path))

    def eval(self, text: str, source: str = "<eval>") -> object:
        """Evaluate `text` (any number of forms) as one transaction."""
        if not isinstance(text, str):
            raise TypeError(
                f"eval wants source text (a str), not {type(text).__name__}"
                + (": decode the bytes first" if isinstance(text, bytes) else "")
            )
        return self._transaction(lambda: self.interp.eval_string(text, source))

    def define(self, name: str, value: object) -> None:
        """Bind a Python value in the global environment (a callable is a procedure,
        usable at compile time, and at run time through `(lift name)`)."""
        self.interp.define(name, value)

    def _transaction(self, body: Callable[[], object]) -> object:
        # Reading, expanding, running the Scheme and linking happen outside `lock`, so
        # a host's control loop keeps its rate through a long evaluation; the lock is
        # taken only to install the new step function between two cycles.
        with self._transactions:
            try:
                return self._transaction_unlocked(body)
            finally:
                self._accepted.clear()

    def _transaction_unlocked(self, body: Callable[[], object]) -> object:
        self.table.begin()
        change = None
        try:
            value = body()
            if self.table.changed():
                step, change, linker = new_step_function(
                    self._step, self._linker, self.table, self.clocks
                )
                if self._native is not None:  # compiled outside the lock: cycles go on
                    self._native.install(step)
                with self.lock:
                    self._link(self.table.take_requests(), step, change)
                if change is not None:
                    change.commit()
                self._linker = linker
            else:  # no signal defined: the same step function (a (start ...) written now)
                self._request(self.table.take_requests())
        except SchemeExit as e:  # (exit N): nothing of the transaction is kept
            if change is not None:
                change.rollback()
            self.table.rollback()
            raise ProgramExit(e.code, e.emergency) from None
        except BaseException as e:
            if change is not None:
                change.rollback()
            self.table.rollback()
            if isinstance(e, GrlError):
                log.info("rejected: %s", e.format().splitlines()[0])
            raise
        changed = self.table.changed()
        self.table.commit()
        self.changed = changed
        if changed:
            self.overruns.new_program()
            log.info("defined or redefined: %s", " ".join(changed))
        for callback in self._relinked:
            callback(self)
        return value

    def _link(
        self,
        requests: list[tuple[Any, ...]] | None = None,
        step: StepFunction | None = None,
        change: Change | None = None,
    ) -> None:
        if step is None:
            self._linker = Linker(self.table, self.clocks)
            step = generate(self._linker.link())
        if self._native is not None:  # backend="c": step.fn becomes the native one
            self._native.install(step)
        old = getattr(self, "_step", None)
        if old is not None:  # what the host feeds or reads keeps its type and shape
            check_bindings(
                old.network,
                step.network,
                set(self._inputs) | set(self._sources),
                set(self._outputs) | self.finite,
                self._accepted,
            )
        # top-level (start ...) / (stop ...): checked now, carried out once installed
        writes = [w for r in requests or () for w in request_writes(step, self.table, *r)]
        old = getattr(self, "_step", None)
        self._state_vec, self._state = carried_state(
            old, step, change, self._state_vec, self._state
        )
        self._inputs = carried_inputs(step, self._inputs)
        self._input_nodes = step.network.inputs
        self._input_at: dict[str, int] = {}  # set_input's: an input's place in _input_vec
        for i, node in enumerate(self._input_nodes):
            self._input_at.setdefault(node.label, i)
        self._input_vec = [self._inputs.get(n.label, n.value) for n in self._input_nodes]
        self._inputs_changed[0] = True
        if old is not None:  # its source is no longer anybody's to show
            linecache.cache.pop(old.filename, None)
        self._step = step
        self._cycle_fn = step.own or step.fn  # what _run_cycle calls
        if change is not None:  # the same definitions, some of them moved
            self._definitions = redescribed(
                self.table, step, self._definitions, self._definition_at
            )
        else:
            self._definitions = describe_definitions(self.table, step)
            self._definition_at = {d.name: i for i, d in enumerate(self._definitions)}
        self.generation += 1
        self._trigger_slots: dict[str, int] = {}  # running(): found once per step function
        self._finite_roots = flat_roots(step, self.finite)
        for j, v in writes:
            self._state_vec[j] = v

    def _request(self, requests: list[tuple[Any, ...]]) -> None:
        """Top-level (start ...) / (stop ...) of a transaction that defined nothing."""
        writes = [w for r in requests for w in request_writes(self._step, self.table, *r)]
        with self.lock:
            for j, v in writes:
                self._state_vec[j] = v

    # --- actions and plans -------------------------------------------------------------

    def start(self, name: str, *args: object) -> None:
        """Trigger the action or plan `name` with `args`, from the next cycle on."""
        with self.lock:
            for j, v in request_writes(self._step, self.table, "start", name, list(args), None):
                self._state_vec[j] = v
        log.info("start %s%s by the host", name, "".join(f" {a!r}" for a in args))

    def stop(self, name: str) -> None:
        """Clear the trigger of the action or plan `name`, from the next cycle on."""
        with self.lock:
            for j, v in request_writes(self._step, self.table, "stop", name, [], None):
                self._state_vec[j] = v
        log.info("stop %s by the host", name)

    def running(self, name: str) -> bool:
        """Whether the action or plan `name` is triggered (as committed now)."""
        slot = self._trigger_slots.get(name)
        if slot is None:  # a host asks every cycle (a viewer's plans table): look up once
            trigger, _ = callee_registers(self.table, name, None)
            slot = self._trigger_slots[name] = slot_of(self._step, trigger)
        return self._state_vec[slot] is not False

    def _log_starts_and_stops(self, nxt: list[Any]) -> None:
        for name, m in by_role(machines(self.table)).items():
            try:
                j = slot_of(self._step, m.trigger)
            except GrlError:
                continue
            was, now = self._state_vec[j] is not False, nxt[j] is not False
            if was != now:
                log.debug("cycle %d: %s %s", self.cycle, name, "starts" if now else "stops")

    def plan_state(self, name: str) -> str:
        """Where the plan `name` is: a readable description of its current state."""

        def read(register: object) -> object:
            return self._state_vec[slot_of(self._step, register)]

        for linked in self._step.network.machines:
            where = linked.describe(name, read)
            if where is not None:
                return where
        raise GrlError(f"{name} is not a plan")

    def sampler(
        self,
        names: Iterable[str],
        plans: Iterable[str] = (),
        vector: Callable[..., Any] | None = None,
    ) -> Callable[[], tuple[Any, ...]]:
        """A function that reads the last cycle in one call, for a host that records
        every cycle (grl.observe): `read()` is a tuple with, for each of `names`, its
        value as `value()` gives it except that a group is the tuple of its fields'
        values and a vector is `vector(array)` (default: a copy; `np.ndarray.tolist`),
        then for each action or plan of `plans` (running, state), the state being
        `plan_state`'s text for a plan and None for an action. It is made for the
        running step function: when `generation` changes, make a new one (an old one
        raises a GrlError)."""
        from .sampling import make_sampler

        return make_sampler(self, names, plans, vector)

    # --- inputs and outputs ----------------------------------------------------------

    @property
    def fallback(self) -> str | None:
        """With backend="c": why the running program runs on the Python back end (the
        located refusal of the C back end), None when it runs native; always None with
        backend="python"."""
        return None if self._native is None else self._native.refused

    def set_input(self, name: str, value: object) -> None:
        """Supply an input's value for the next cycles (checked against its default)."""
        i = self._input_at.get(name)
        if i is None:
            raise InputError(f"{name} is not an input of this program")
        v = check_input(name, value, self._input_nodes[i].value)
        self._inputs[name] = v
        self._input_vec[i] = v
        self._inputs_changed[0] = True

    def on_input(self, name: str, source: Callable[[], object]) -> None:
        """Call `source()` before every cycle for the input's value (a sensor driver).

        Its value is checked like `set_input`'s; if it raises or is refused, the cycle
        does not run."""
        if name not in self._input_at:
            raise InputError(f"{name} is not an input of this program")
        self._sources[name] = source

    def on_output(self, name: str, callback: Callable[[object], None]) -> None:
        """Call `callback(value)` with the output's value after every cycle."""
        self._output_cell(name)
        self._outputs.setdefault(name, []).append(callback)

    def require_finite(self, *names: str) -> None:
        """Treat these outputs as motor commands (SPEC §10.1): a cycle in which one of
        them holds NaN or ±inf fails with a MotorFault and commits nothing."""
        for name in names:
            self._output_cell(name)
        with self.lock:
            self.finite.update(names)
            self._finite_roots = flat_roots(self._step, self.finite)

    def zero_value(self, name: str) -> object:
        """The output's zero command: its value with every number 0.0 and every
        boolean #f, of the type `value(name)` gives (what a host sends on a fault)."""
        self._output_cell(name)
        x = self._step.network.cells.get(name)
        if x is None:
            raise GrlError(f"{name} is not in the running program")
        return zero(x)

    def _output_cell(self, name: str) -> None:
        cell = self.table.cells.get(name)
        if cell is None or cell.role != "output":
            raise GrlError(f"{name} is not an output of this program")

    def value(self, name: str) -> object:
        """The value the named signal had in the last cycle (`time`, `dt` and
        `cycle` too, unless the program defines signals of those names)."""
        values = self._values
        r = self._values_roots.get(name)
        if type(r) is int and values is not None and name in self._step.roots:
            v = values[r]  # the common case, read every cycle: a number, a boolean
            if not isinstance(v, np.ndarray):  # (a vector: the host's own copy, below)
                return v
        if name not in self._step.roots:
            if name in CLOCKS:
                if self._values is None or self._clock is None:
                    raise GrlError("no cycle has run yet")
                return self._clock[CLOCKS.index(name)]
            raise GrlError(
                f"no signal named {name}" + did_you_mean(name, [*self._step.roots, *CLOCKS])
            )
        if self._values is None or name not in self._values_roots:
            raise GrlError(f"no cycle has run since {name} was defined")
        return root_value(self._values_roots[name], self._values)

    def names(self) -> list[str]:
        """Every named signal of the running program (inputs, outputs, actions, ...)."""
        return list(self._step.roots)

    def definitions(self) -> list[Definition]:
        """What the running program defines: name, role (input, output, signal,
        register, action, plan, accumulator), type ("number", "bool", "symbol", "any",
        or a group type's name such as "rt-vector"), shape (() or (n,)), source span."""
        return list(self._definitions)

    def size(self) -> int:
        """How many nodes the linked network has (what one cycle computes)."""
        return len(self._step.network.nodes)

    def definition(self, name: str) -> Definition | None:
        """The running program's definition of `name` (see `definitions()`), or None."""
        return next((d for d in self.definitions() if d.name == name), None)

    def is_bound(self, name: str) -> bool:
        """Whether the Scheme global `name` has a value (a procedure, a signal, ...)."""
        return self.interp.is_bound(name)

    def lookup(self, name: str) -> object:
        """The value of the Scheme global `name` (a GrlError if it has none)."""
        return self.interp.lookup(name)

    def global_names(self) -> list[str]:
        """Every bound Scheme global (procedures, signals' names, the library)."""
        return self.interp.global_names()

    def allow_change(self, *names: str) -> None:
        """Let the next load or eval change the type, shape or role of these inputs and
        outputs, which the host feeds or reads (set_input, on_input, on_output,
        require_finite): without it such a redefinition is refused with a LinkError and
        the old program runs on. The permission ends with that transaction."""
        for name in names:
            if name not in self.table.cells:
                raise GrlError(
                    f"allow_change: {name} is not defined"
                    + did_you_mean(str(name), self.table.cells)
                )
        self._accepted.update(names)

    def on_relink(self, callback: Callable[[Runtime], None]) -> None:
        """Call `callback(runtime)` after every accepted load or eval (a host learns that
        inputs or outputs may have been added or changed: see `definitions()`)."""
        self._relinked.append(callback)

    # --- running ---------------------------------------------------------------------

    def step(self, n: int = 1, dt: float | None = None) -> None:
        """Run `n` cycles in simulated time (time = cycle * dt).

        With `dt`, each of these cycles lasts `dt` seconds instead of the Runtime's own
        step (a host with a measured period): `time` goes on from the end of the last
        cycle, and later plain steps go on from there at the Runtime's `dt`."""
        # A host calls step() once a cycle: what it costs beside the network is the fixed
        # cost of every tick (issue 28), hence the cheap checks first and the lock taken
        # with acquire/release (cheaper than `with`). The cycle itself reads
        # `_one_cycle` each time: a callback may switch to real time in between.
        if type(n) is int and n == 1 and dt is None:  # the common call, without a loop
            lock = self.lock
            lock.acquire()
            try:
                t0, c0 = self._time_base  # _sim_time_at(self.cycle), inlined
                c, d = self.cycle, self.dt
                self._one_cycle(t0 + (c - c0) * d if c0 else c * d, d)
            finally:
                lock.release()
            return
        if type(n) is not int or n < 0:
            n = count("step", n)
        if dt is not None:
            dt = positive("step: dt", dt)
        lock = self.lock
        for _ in range(n):
            lock.acquire()
            try:
                t = self._sim_time_at(self.cycle)
                if dt is None:
                    self._one_cycle(t, self.dt)
                else:
                    self._one_cycle(t, dt)
                    self._time_base = (t + dt, self.cycle)  # the next cycle starts here
            finally:
                lock.release()

    def _sim_time(self) -> float:
        return self._sim_time_at(self.cycle)

    def _run_cycle(self, t: float, dt: float) -> None:
        # What a host has not asked for costs a truth test: no input sources, history,
        # motor commands, traces or output callbacks, no loop over them.
        if self._sources:
            self._read_sources()
        step = self._step
        history = self.history
        if history is not None:  # what the cycle starts from, before the step can change it
            frame = Frame(
                self.cycle,
                t,
                dt,
                tuple(self._input_vec),
                tuple(self._state_vec),
                step,
                self.generation,
            )
        try:
            values, nxt = self._cycle_fn(self._input_vec, self._state_vec, t, dt, self.cycle)
        except Exception as e:  # any failure of a cycle is reported
            err = cycle_error(step, e, self.cycle)
            log_raised(err)
            raise err from None
        except SchemeExit as e:  # a lifted Scheme procedure called (exit)
            raise ProgramExit(e.code, e.emergency) from None
        if self._finite_roots:
            self._check_finite(step, values)
        # commit: the whole cycle at once, before the host sees it (a callback that
        # raises cannot leave the state committed but the cycle counted as not run)
        if step.network.machines and log.isEnabledFor(logging.DEBUG):
            self._log_starts_and_stops(nxt)
        self._state_vec = nxt
        self._values = values
        self._values_roots = step.roots
        self._clock = (t, dt, self.cycle)  # value("time"), value("dt"), value("cycle")
        self.time = t
        self.cycle += 1
        if history is not None:
            history.keep(frame)
        if self._traces:
            for trace in self._traces:
                trace.record(self)
        if self._outputs:
            self._call_outputs()

    def _read_sources(self) -> None:
        for name, source in self._sources.items():
            try:
                value = source()
            except Exception as e:  # a failing driver is reported, not fatal
                raise InputError(
                    f"the source of input {name} failed: {type(e).__name__}: {e}"
                ) from None
            self.set_input(name, value)

    def _check_finite(self, step: StepFunction, values: tuple[Any, ...]) -> None:
        for name, i in self._finite_roots:  # a motor command must be finite (SPEC §10.1)
            v = values[i]
            if not finite(v):
                fault = motor_fault(step, name, values, self.cycle)
                log_raised(fault)
                raise fault

    def _call_outputs(self) -> None:
        failed: tuple[str, Callable[[object], object], Exception] | None = None
        for name, callbacks in self._outputs.items():
            v = self.value(name)
            for cb in callbacks:  # one failing callback does not starve the others
                try:
                    cb(v)
                except Exception as e:  # reported to the host, below
                    failed = failed or (name, cb, e)
        if failed is not None:
            name, cb, error = failed
            raise callback_error(self.cycle - 1, name, cb, error) from error

    def run(
        self,
        cycles: int | None = None,
        hz: float | None = None,
        until: Callable[[Runtime], bool] | None = None,
    ) -> dict[str, Any]:
        """Run until `cycles` have run or `until(runtime)` is true.

        Simulated time by default; with `hz`, real time on a deadline scheduler
        (each deadline is the previous one plus the period, so lateness does not
        accumulate). Returns the achieved rate and the lateness statistics.
        """
        if cycles is None and until is None:
            raise GrlError("run needs cycles or until (or use the REPL's ,run)")
        if cycles is not None:
            count("run: cycles", cycles)
        if hz is not None:
            positive("run: hz", hz)
        host_hz = self.hz
        if hz:
            self.real_time(hz)
        try:
            return self._run(cycles, hz, until)
        finally:
            if hz:
                self.real_time(host_hz)

    def _run(
        self, cycles: int | None, hz: float | None, until: Callable[[Runtime], bool] | None
    ) -> dict[str, Any]:
        return run_loop(
            lambda t, dt: self._one_cycle(t, dt),
            lambda: self._one_cycle(self._sim_time(), self.dt),
            self.lock,
            cycles,
            hz,
            (lambda: until(self)) if until else None,
        )

    def real_time(self, hz: float | None) -> None:
        """Say that the host runs the cycles `hz` times a second of wall time (its own
        loop: the REPL's; `run(hz=...)` says it for its run), or None: not in real time.

        Each cycle is then timed; the first of a program (each load or eval that
        defines something makes a new one) and rate to take longer than its period is
        an overrun told once, naming the signal that cost most (`cycle 3 took 1140 ms
        at 20 Hz: most of it in bs`): to the `on_overrun` callbacks, or with none as a
        warning of the logger `grl`. Every overrun is counted in `overruns`."""
        if hz is not None:
            positive("real_time: hz", hz)
        with self.lock:
            if hz == self.hz:
                return
            if isinstance(self._one_cycle, Pace):
                self._one_cycle.close()
            self.hz = hz
            self._one_cycle = self._run_cycle if hz is None else Pace(self, hz)

    def on_overrun(self, callback: Callable[[Overrun], None]) -> None:
        """Call `callback(overrun)` when an overrun is told (see `real_time`); `str` of
        it is the sentence to show. It runs in the cycle's thread, after the commit."""
        self.overrun_callbacks.append(callback)

    # --- tracing and inspection ------------------------------------------------------

    def trace(self, names: Iterable[str]) -> Trace:
        """Record the named signals' values every cycle from now on."""
        names = list(names)
        for n in names:
            if n not in self._step.roots and n not in CLOCKS:
                raise GrlError(
                    f"cannot trace {n}: no signal has that name"
                    + did_you_mean(n, [*self._step.roots, *CLOCKS])
                )
        t = Trace(names)
        self._traces.append(t)
        return t

    def generated_source(self, name: str | None = None) -> str:
        """The step function's Python source, or the lines computing one signal."""
        if name is None:
            return self._step.source
        if name not in self._step.roots:
            raise GrlError(f"no signal named {name}")
        out = self._step.lines_of(name)  # as the generator recorded them
        return "\n".join(out) if out else f"# {name} is a constant or an alias"

    def arbitrations(self) -> list[Arbitration]:
        """Each arbitration of the running program whose behaviors have names: its
        `name` (the definition it is in), `op`, `behaviors`, and `winner(activations)`."""
        return arbitrations(self.table)

    def dot(self, name: str | None = None) -> str:
        """The running network as Graphviz DOT: a node per signal, an edge per input
        read; with `name`, only what that signal depends on."""
        from grl.compiler.dot import network_dot

        return network_dot(self._step.network, name)

    @property
    def committed_state(self) -> tuple[Any, ...]:
        """The committed state, one value per slot of `step_function.slots`: what the
        next cycle starts from, with the (start ...) of the program's top level in it
        (the C back end's initial state)."""
        return tuple(self._state_vec)

    @property
    def step_function(self) -> StepFunction:
        return self._step


CLOCKS = ("time", "dt", "cycle")


__all__ = ["Runtime", "Trace", "Definition"]
