"""An interactive session without a terminal: a runtime, its control loop, and what each
input does. The REPL (repl/) and the Jupyter kernel (grl/kernel) are two front ends of it.

`Session.handle(text)` evaluates one input (forms or a meta-command) and hands what the
user should see to its `Frontend`: lines of text, a result, an error, a rich display. The
prompt only reads lines; the kernel only turns these into Jupyter's messages.
"""

from __future__ import annotations

import threading
from collections import deque
from collections.abc import Callable
from typing import TYPE_CHECKING

from grl import GrlError, IncompleteInput, ProgramExit, RunError, Runtime, Signal
from grl.interactive.changes import Before, ends_in_definition
from grl.interactive.frontend import Frontend
from grl.interactive.loop import ControlLoop
from grl.interactive.shown import status
from grl.reader import UNSPECIFIED, read_all, write_string

if TYPE_CHECKING:
    from grl.interactive.robot import RobotHost
    from grl.observe import Observer
    from grl.sim import Simulation, World

VALUES_KEPT = 5000
"""Cycles of traced values kept for `,plot` (the oldest are dropped)."""


OWN = "%"  # the session's own signals (a breakpoint's, %break-1) are not the program's


class Quit(Exception):
    """`,quit` or `(exit N)`: the session is over; `status` is the process's exit status."""

    def __init__(self, status: int = 0) -> None:
        super().__init__(status)
        self.status = status


class Session:
    """One program being changed live: the runtime, the simulator if any, the loop.

    `source_name` names the inputs (<repl-1>, <cell-2>, ...); `unit` is what a front end
    calls one input in ,help ("input", "cell")."""

    loop: ControlLoop  # made by _start, again at each reset

    def __init__(
        self,
        file: str | None = None,
        world: str | None = None,
        hz: float = 20.0,
        write: Callable[[str], None] = print,
        run: bool = True,
        foxglove: tuple[str, int] | None = None,
        robot: dict | None = None,
        record: str = "",
        frontend: Frontend | None = None,
        source_name: str = "repl",
        unit: str = "input",
        history: float = 60.0,
        backend: str = "python",
    ) -> None:
        self.backend = backend  # what runs each step function: "python" or "c"
        self.frontend = frontend if frontend is not None else Frontend(write)
        self.write = self.frontend.write
        self.source_name = source_name
        self.unit = unit
        self.history_seconds = history  # the runtime's history (0: none)
        # why the loop stopped by itself (`break 1: bumper`), until cycles run again
        self.stopped: str | None = None
        self.file = file
        self.record = record  # an MCAP file to record the session's cycles to, if asked for
        self.robot = robot  # the bridge's options: profile, connect, listen, namespace
        self.foxglove = foxglove  # (host, port) of a live Foxglove view, if asked for
        self.observer: Observer | None = None  # the live view's Observer
        self.recording: Observer | None = None  # the recording's (--record, ,record FILE)
        self.world = world
        self.hz = hz
        self.inputs = 0
        self.last_error: GrlError | None = None
        # the toolbar's error: the last one, until it is over (see report)
        self.toolbar_error: GrlError | None = None
        self._error_of_cycle = False
        self.errors = 0  # inputs and cycles that failed, for a scripted session's status
        self.watched: list[str] = []
        self.traced: list[str] = []
        self._traced_last: list[str] = []
        self.recorded: list[str] = []  # names kept in `values` besides the traced ones
        self.values: deque[tuple[float, dict[str, object]]] = deque(maxlen=VALUES_KEPT)
        self.after_cycle: list[Callable[[], None]] = []  # called (under the lock) per cycle
        self.results: list[object] = [UNSPECIFIED, UNSPECIFIED, UNSPECIFIED]
        self._callees: tuple[object, list[tuple[str, bool]]] = (None, [])
        self._toolbar = ""
        self._start(run)

    # --- the program -----------------------------------------------------------------

    def _start(self, run: bool) -> None:
        self.rt = Runtime(dt=1.0 / self.hz, backend=self.backend)
        self.rt.on_overrun(self._overran)
        if self.history_seconds:
            self.rt.keep_history(self.history_seconds, hz=self.hz)
        self.stopped = None
        self.sim: Simulation | None = None
        self.host: RobotHost | None = None
        if self.file:
            try:
                self.rt.load(self.file)
            except GrlError as e:
                self.report(e)
        self._world: World | None = None
        if self.world:
            from grl.sim import load_world

            try:
                self._world = load_world(self.world)
            except GrlError as e:
                self.report(e)
            self.attach(starting=True)
        from grl.interactive.robot import start as start_robot

        self.host = start_robot(self.robot, self.hz, self.write, self.report)
        if self.host is not None:
            self.attach(starting=True)
        for name in ("*1", "*2", "*3", "*e"):
            self.rt.define(name, UNSPECIFIED if name != "*e" else False)
        if self.foxglove:
            self._observe()
        if self.record:
            record, self.record = self.record, ""  # once: a ,reset does not write over it
            try:
                self.start_recording(record)
            except GrlError as e:
                self.report(e)
        self.loop = ControlLoop(self.rt.lock, self.cycle, self._cycle_failed, self.hz)
        if run:
            self.loop.resume()

    def reset(self) -> None:
        """A fresh runtime (the file reloaded), the loop as it was: running or paused."""
        running = self.loop.running
        if self.recording is not None:  # a fresh runtime is another run: record it anew
            self.stop_recording()
        self.close()
        self.last_error = self.toolbar_error = None
        self.values.clear()
        self.after_cycle.clear()  # the hooks of the old runtime (its breakpoints)
        self._start(running)

    def use_world(self, spec: str) -> None:
        """Drive the simulated robot in the world `spec` (a name or a file) from now on."""
        from grl.sim import load_world

        world = load_world(spec)
        with self.rt.lock:
            self.world, self._world, self.sim = spec, world, None
        self.values.clear()
        self.attach(starting=True)

    def attach(self, starting: bool = False) -> None:
        """Put the program on the simulated robot once it defines the output base
        (or on a real one, through the bridge, once it defines a profile's output).
        Called after every input: an input or behavior defined since is fed too."""
        if self.host is not None:
            try:
                self.host.attach(self.rt, starting)
            except GrlError as e:
                self.report(e)
            return
        if self._world is None:
            return
        if self.sim is not None:
            self._resense()
            return
        from grl.sim import Simulation

        if "base" not in self.rt.names():
            if starting:
                self.write(
                    "running without the simulator until the program defines the output base"
                )
            return
        with self.rt.lock:
            self.sim = Simulation(self.rt, self._world)
            from grl.observe import watch_simulation

            for o in self._observers():
                watch_simulation(o, self.sim)
        if not starting:
            self.write(f"the simulated robot in {self._world.name} is driven by base now")

    def _resense(self) -> None:
        # an input or behavior defined at the prompt must be fed and counted too
        with self.rt.lock:
            if self.sim is not None:
                self.sim.relink()

    def _observe(self) -> None:
        """Serve the live view: every cycle, redefinition and error goes to Foxglove."""
        from grl.observe import Observer, watch_simulation

        try:
            self.observer = Observer(self.rt, serve=self.foxglove, host=self._host_name())
        except GrlError as e:
            self.report(e)
            return
        if self.sim is not None:
            watch_simulation(self.observer, self.sim)
        if self.observer.server is not None:
            self.write(f"foxglove: {self.observer.server.url}")

    def _observers(self) -> list[Observer]:
        return [o for o in (self.observer, self.recording) if o is not None]

    def _host_name(self) -> str:
        return "grl kernel" if self.source_name == "cell" else "grl repl"

    def start_recording(self, path: str) -> None:
        """Record every cycle from the next one to the MCAP file `path` (with the watched
        signals, redefinitions and errors), until stop_recording or the session's end."""
        from grl.observe import Observer, watch_simulation

        if self.recording is not None:
            raise GrlError(
                f"already recording to {self.recording_path()} (,record stop finishes it)"
            )
        with self.rt.lock:  # the loop publishes to what is here at its next cycle
            recording = Observer(
                self.rt,
                record=path,
                program=self.file,
                host=self._host_name(),
                watch=[n for n in self.watched if n in self.rt.names()],
            )
            if self.sim is not None:
                watch_simulation(recording, self.sim)
            self.recording = recording
        self.write(f"recording to {path}")

    def recording_path(self) -> str | None:
        """The MCAP file the session is recording to, if any."""
        file = self.recording.file if self.recording is not None else None
        return file.path if file is not None else None

    def stop_recording(self) -> None:
        """Finish the recording (its end metadata written) and say how many cycles it has."""
        recording = self.recording
        if recording is None:
            raise GrlError("not recording (,record FILE.mcap starts)")
        path = self.recording_path()
        with self.rt.lock:
            self.recording = None
            cycles = self.rt.cycle
        recording.close()  # outside the lock: the writer finishes while the loop goes on
        self.write(f"recorded to {path} until cycle {cycles}")

    def restart_trace(self) -> None:
        """The next cycle prints every traced value, changed or not (the list changed)."""
        self._traced_last = []

    def sync_watch(self) -> None:
        """The live view publishes the watched signals too (/grl/signals/NAME)."""
        with self.rt.lock:
            for o in self._observers():
                o.unwatch()
                o.watch(*[n for n in self.watched if n in self.rt.names()])

    def cycle(self) -> None:
        """One cycle (the caller holds the runtime's lock): on the robot, the simulator or
        the bare runtime, then the observers, the traced values and `after_cycle`."""
        # the loop's cycles are real time (an overrun is told); ,step's are not
        hz = self.loop.hz if self.loop.running else None
        if hz != self.rt.hz:
            self.rt.real_time(hz)
        if self.host is not None and self.host.step():
            pass  # the bridge ran the cycle on the robot
        elif self.sim is not None:
            self.sim.step()
        else:
            self.rt.step()
        if self._error_of_cycle:  # this cycle ran: the one that failed is over
            self.toolbar_error, self._error_of_cycle = None, False
        for o in self._observers():
            o.publish()
        if self.traced:
            shown = []
            for name in self.traced:
                try:
                    shown.append(f"{name}={write_string(self.rt.value(name))}")
                except GrlError:
                    shown.append(f"{name}=?")
            if shown != self._traced_last:  # only changes: a steady signal stays quiet
                self._traced_last = shown
                self.write(f"[cycle {self.rt.cycle - 1}] " + " ".join(shown))
        names = list(dict.fromkeys([*self.traced, *self.recorded]))
        if names:
            row = {}
            for name in names:
                try:
                    row[name] = self.rt.value(name)
                except GrlError:
                    pass
            self.values.append((self.rt.time, row))
        if self.stopped is not None and self.loop.running:  # resumed: that is over
            self.stopped = None
        for hook in list(self.after_cycle):
            hook()

    def stop_here(self, why: str) -> None:
        """Pause the loop after this cycle, and stop a ,step's cycles too, saying why
        (an `after_cycle` hook's: a breakpoint); the toolbar shows it until cycles run."""
        self.stopped = why
        self.loop.pause()
        self.write(why)

    def run_cycles(self, n: int | None = None, done: threading.Event | None = None) -> int:
        """Run `n` cycles (or until `done` is set) in a worker thread, the loop paused;
        Ctrl-C (which only reaches the main thread) then stops them between cycles, never
        in the middle of one's commit, and is raised again. Returns the cycles run."""
        stop = done if done is not None else threading.Event()
        failure: list[BaseException] = []
        ran = [0]

        def work() -> None:
            try:
                with self.rt.lock:
                    self.stopped = None
                    while not stop.is_set() and (n is None or ran[0] < n):
                        self.cycle()
                        ran[0] += 1
                        if self.stopped is not None:  # a breakpoint: stepping stops too
                            break
            except BaseException as e:  # raised again by the calling thread below
                failure.append(e)
                stop.set()

        worker = threading.Thread(target=work, name="grl-step", daemon=True)
        worker.start()
        try:
            while worker.is_alive():
                worker.join(0.05)
        except KeyboardInterrupt:
            stop.set()
            worker.join()
            raise
        if failure:
            raise failure[0]
        return ran[0]

    def _overran(self, overrun: object) -> None:
        """A cycle took longer than the loop's period (told once per program and rate)."""
        self.write(str(overrun))
        for o in self._observers():
            o.log(str(overrun), "warning")

    def _cycle_failed(self, e: GrlError) -> None:
        self.report(e, cycle=True)
        self.write("the control loop is paused (,resume continues)")

    def report(self, e: GrlError, cycle: bool = False) -> None:
        """Report `e` once: to the front end, the live view, as *e, in the toolbar.

        The toolbar shows it until it is over: a cycle's error (`cycle`, or any RunError,
        as ,step raises them) until a later cycle runs, an input's until an input is
        accepted."""
        for o in self._observers():
            o.error(e)
        self.errors += 1
        self.last_error = self.toolbar_error = e
        self._error_of_cycle = cycle or isinstance(e, RunError)
        self.rt.define("*e", e)
        self.frontend.error(e)

    def _accepted(self) -> None:
        """An input went through without an error: an input's error is over."""
        if self.toolbar_error is not None and not self._error_of_cycle:
            self.toolbar_error = None

    def close(self) -> None:
        self.loop.close()
        if self.host is not None:
            self.host.close()  # the robot's zero command
            self.host = None
        for o in self._observers():
            o.close()
        self.observer = self.recording = None

    # --- one input -------------------------------------------------------------------

    def handle(self, text: str) -> None:
        """Evaluate one input: a meta-command (`,name args`) or any number of forms."""
        stripped = text.strip()
        if not stripped:
            return
        errors = self.errors
        try:
            if stripped.startswith(","):
                from grl.interactive.commands import run_command

                run_command(self, stripped[1:])
            else:
                self.evaluate(text)
            if self.errors == errors:
                self._accepted()
        except (Quit, KeyboardInterrupt):
            raise
        except ProgramExit as e:  # (exit) from a meta-command's evaluation
            raise Quit(e.status) from None
        except Exception as e:  # a bug of grl's must not end the session
            self.report(GrlError(f"internal error in grl, please report: {type(e).__name__}: {e}"))

    def load(self, path: str) -> None:
        """Evaluate the file `path` as one transaction, saying what it redefined."""
        before = Before(self.rt, self._plans())
        self.rt.load(path)
        self._changed(before)
        self.write(f"loaded {path}")

    def _changed(self, before: Before) -> None:
        """Say what an accepted input changed, and drive the robot with what it defined."""
        changes = before.changes(self.rt, self._plans())
        if changes:
            self.write("; ".join(changes))
            for o in self._observers():
                o.log("; ".join(changes))
        self.attach()

    def _plans(self) -> list[str]:
        return [name for name, is_plan in self.callees() if is_plan]

    def evaluate(self, text: str) -> object:
        # The evaluation runs without the runtime's lock (Runtime takes it only to
        # install the result), so the control loop keeps its rate meanwhile.
        self.inputs += 1
        source = f"<{self.source_name}-{self.inputs}>"
        before = Before(self.rt, self._plans())
        try:
            value = self.rt.eval(text, source=source)
        except ProgramExit as e:
            raise Quit(e.status) from None
        except GrlError as e:
            self.report(e)
            return UNSPECIFIED
        self._changed(before)
        if value is not UNSPECIFIED and value is not None and not ends_in_definition(text):
            self.results = [value, *self.results[:2]]
            for name, v in zip(("*1", "*2", "*3"), self.results):
                self.rt.define(name, v)
            self.show_result(value)
        return value

    def show_result(self, value: object) -> None:
        """Say what an input evaluated to (a notebook shows it as the cell's result)."""
        self.frontend.result(self.show_value(value))

    def display(self, data: dict[str, str]) -> None:
        """A rich output ({MIME type: data}): a table, a picture, SVG."""
        self.frontend.display(data)

    def show_value(self, value: object) -> str:
        """A value as the REPL prints it; a named signal with its last-cycle value."""
        text = write_string(value)
        if isinstance(value, Signal) and value.name and value.name in self.rt.names():
            try:
                with self.rt.lock:
                    now = self.rt.value(value.name)
            except GrlError as e:
                return f"{text} ({e.sentence()})"
            return f"{text} = {write_string(now)}"
        return text

    def value_text(self, name: str) -> str:
        """A signal's value in the last cycle as Scheme writes it, or why it has none."""
        try:
            with self.rt.lock:
                return write_string(self.rt.value(name))
        except GrlError as e:
            return f"({e.sentence()})"

    # --- reading the state -------------------------------------------------------------

    def callees(self) -> list[tuple[str, bool]]:
        """Every action and plan of the program: (name, is a plan)."""
        generation = self.rt.generation
        if self._callees[0] != generation:
            found = [
                (d.name, d.role == "plan")
                for d in self.rt.definitions()
                if d.role in ("action", "plan")
            ]
            self._callees = (generation, found)
        return self._callees[1]

    def toolbar(self) -> str:
        """The bottom line: rate, cycle, running plans, watched values, last error."""
        if not self.rt.lock.acquire(timeout=0.05):
            return self._toolbar
        try:
            parts = status(self)
            self._toolbar = " " + " | ".join(parts)
        except GrlError:
            pass
        finally:
            self.rt.lock.release()
        return self._toolbar

    def completions(self) -> list[str]:
        """Every global name and signal name (for tab completion)."""
        names = set(self.rt.global_names()) | set(self.program_names())
        return sorted(n for n in names if not n.startswith(OWN))

    def program_names(self) -> list[str]:
        """The program's named signals, without the session's own (breakpoints)."""
        return [n for n in self.rt.names() if not n.startswith(OWN)]

    def is_complete(self, text: str) -> bool:
        """Whether `text` can be evaluated now (a meta-command or balanced forms)."""
        return text.strip().startswith(",") or complete(text)


def complete(text: str) -> bool:
    """Whether the forms of `text` are complete (a syntax error is: evaluating it says
    where), so a front end knows whether to read another line."""
    if not text.strip():
        return True
    try:
        read_all(text, "<input>")
    except IncompleteInput:
        return False
    except GrlError:
        return True
    return True
