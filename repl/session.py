"""A REPL session without a terminal: a runtime, its control loop, and what each input does.

`Session.handle(text)` evaluates one input (forms or a meta-command) and writes what
the user should see through `write`; the prompt (repl/app.py) only reads lines.
"""

from __future__ import annotations

from collections.abc import Callable

from grl import GrlError, ProgramExit, RunError, Runtime, Signal
from grl.reader import UNSPECIFIED, read_all, write_string
from grl_repl.loop import ControlLoop
from grl_repl.shown import toolbar_value


class Quit(Exception):
    """`,quit` or `(exit N)`: the session is over; `status` is the process's exit status."""

    def __init__(self, status: int = 0) -> None:
        super().__init__(status)
        self.status = status


class Session:
    """One program being changed live: the runtime, the simulator if any, the loop."""

    source_name = "repl"  # inputs are the sources <repl-1>, <repl-2>, ...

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
    ) -> None:
        self.file = file
        self.record = record  # an MCAP file to record the session's cycles to, if asked for
        self.robot = robot  # the bridge's options: profile, connect, listen, namespace
        self.foxglove = foxglove  # (host, port) of a live Foxglove view, if asked for
        self.observer = None  # the live view's Observer
        self.recording = None  # the recording's Observer (--record, ,record FILE.mcap)
        self.world = world
        self.hz = hz
        self.write = write
        self.inputs = 0
        self.last_error: GrlError | None = None
        # the toolbar's error: the last one, until it is over (see _error)
        self.toolbar_error: GrlError | None = None
        self._error_of_cycle = False
        self.errors = 0  # inputs and cycles that failed, for a scripted session's status
        self.watched: list[str] = []
        self.traced: list[str] = []
        self._traced_last: list[str] = []
        self.results: list[object] = [UNSPECIFIED, UNSPECIFIED, UNSPECIFIED]
        self.loop: ControlLoop | None = None
        self._callees: tuple[object, list[tuple[str, bool]]] = (None, [])
        self._toolbar = ""
        self._start(run)

    # --- the program -----------------------------------------------------------------

    def _start(self, run: bool) -> None:
        self.rt = Runtime(dt=1.0 / self.hz)
        self.rt.on_overrun(self._overran)
        self.sim = None
        if self.file:
            try:
                self.rt.load(self.file)
            except GrlError as e:
                self._error(e)
        self._world = None
        if self.world:
            from grl.sim import load_world

            try:
                self._world = load_world(self.world)
            except GrlError as e:
                self._error(e)
            self._attach(starting=True)
        from grl_repl.robot import start as start_robot

        self.host = start_robot(self.robot, self.hz, self.write, self._error)
        if self.host is not None:
            self._attach(starting=True)
        for name in ("*1", "*2", "*3", "*e"):
            self.rt.define(name, UNSPECIFIED if name != "*e" else False)
        if self.foxglove:
            self._observe()
        if self.record:
            record, self.record = self.record, ""  # once: a ,reset does not write over it
            try:
                self.start_recording(record)
            except GrlError as e:
                self._error(e)
        self.loop = ControlLoop(self.rt.lock, self._cycle, self._cycle_failed, self.hz)
        if run:
            self.loop.resume()

    def _attach(self, starting: bool = False) -> None:
        """Put the program on the simulated robot once it defines the output base
        (or on a real one, through the bridge, once it defines a profile's output)."""
        if getattr(self, "host", None) is not None:
            try:
                self.host.attach(self.rt, starting)
            except GrlError as e:
                self._error(e)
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
            self.sim.relink()

    def _observe(self) -> None:
        """Serve the live view: every cycle, redefinition and error goes to Foxglove."""
        from grl.observe import Observer, watch_simulation

        try:
            self.observer = Observer(self.rt, serve=self.foxglove, host="grl repl")
        except GrlError as e:
            self._error(e)
            return
        if self.sim is not None:
            watch_simulation(self.observer, self.sim)
        self.write(f"foxglove: {self.observer.server.url}")

    def _observers(self) -> list:
        return [o for o in (self.observer, self.recording) if o is not None]

    def start_recording(self, path: str) -> None:
        """Record every cycle from the next one to the MCAP file `path` (with the watched
        signals, redefinitions and errors), until stop_recording or the session's end."""
        from grl.observe import Observer, watch_simulation

        if self.recording is not None:
            raise GrlError(
                f"already recording to {self.recording.file.path} (,record stop finishes it)"
            )
        with self.rt.lock:  # the loop publishes to what is here at its next cycle
            recording = Observer(
                self.rt,
                record=path,
                program=self.file,
                host="grl repl",
                watch=[n for n in self.watched if n in self.rt.names()],
            )
            if self.sim is not None:
                watch_simulation(recording, self.sim)
            self.recording = recording
        self.write(f"recording to {path}")

    def stop_recording(self) -> None:
        """Finish the recording (its end metadata written) and say how many cycles it has."""
        recording = self.recording
        if recording is None:
            raise GrlError("not recording (,record FILE.mcap starts)")
        path = recording.file.path
        with self.rt.lock:
            self.recording = None
            cycles = self.rt.cycle
        recording.close()  # outside the lock: the writer finishes while the loop goes on
        self.write(f"recorded to {path} until cycle {cycles}")

    def sync_watch(self) -> None:
        """The live view publishes the watched signals too (/grl/signals/NAME)."""
        with self.rt.lock:
            for o in self._observers():
                o.unwatch()
                o.watch(*[n for n in self.watched if n in self.rt.names()])

    def _cycle(self) -> None:
        # the loop's cycles are real time (an overrun is told); ,step's are not
        loop = self.loop
        hz = loop.hz if loop is not None and loop.running else None
        if hz != self.rt.hz:
            self.rt.real_time(hz)
        if getattr(self, "host", None) is not None and self.host.step():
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

    def _overran(self, overrun: object) -> None:
        """A cycle took longer than the loop's period (told once per program and rate)."""
        self.write(str(overrun))
        for o in self._observers():
            o.log(str(overrun), "warning")

    def _cycle_failed(self, e: GrlError) -> None:
        self._error(e, cycle=True)
        self.write("the control loop is paused (,resume continues)")

    def _error(self, e: GrlError, cycle: bool = False) -> None:
        """Report `e` (once: above the prompt, to the live view, as *e, in the toolbar).

        The toolbar shows it until it is over: a cycle's error (`cycle`, or any RunError,
        as ,step raises them) until a later cycle runs, an input's until an input is
        accepted."""
        for o in self._observers():
            o.error(e)
        self.errors += 1
        self.last_error = self.toolbar_error = e
        self._error_of_cycle = cycle or isinstance(e, RunError)
        self.rt.define("*e", e)
        self.write(e.format())

    def _accepted(self) -> None:
        """An input went through without an error: an input's error is over."""
        if self.toolbar_error is not None and not self._error_of_cycle:
            self.toolbar_error = None

    def close(self) -> None:
        if self.loop is not None:
            self.loop.close()
        if getattr(self, "host", None) is not None:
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
                from grl_repl.commands import run_command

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
            self.write(f"internal error in grl, please report: {type(e).__name__}: {e}")

    def evaluate(self, text: str) -> object:
        # The evaluation runs without the runtime's lock (Runtime takes it only to
        # install the result), so the control loop keeps its rate meanwhile.
        self.inputs += 1
        source = f"<{self.source_name}-{self.inputs}>"
        before = self._definitions()
        with self.rt.lock:
            plans = self._plan_states()
        try:
            value = self.rt.eval(text, source=source)
        except ProgramExit as e:
            raise Quit(e.status) from None
        except GrlError as e:
            self._error(e)
            return UNSPECIFIED
        changes = self._changes(before)
        with self.rt.lock:
            changes += [
                f"{name} restarted"
                for name, state in self._plan_states().items()
                if name in plans
                and state.endswith("starting at its entry")
                and not plans[name].endswith("starting at its entry")
            ]
        if changes:
            self.write("; ".join(changes))
            for o in self._observers():
                o.log("; ".join(changes))
        self._attach()
        if value is not UNSPECIFIED and value is not None and not _ends_in_definition(text):
            self.results = [value, *self.results[:2]]
            for name, v in zip(("*1", "*2", "*3"), self.results):
                self.rt.define(name, v)
            self.show_result(value)
        return value

    def show_result(self, value: object) -> None:
        """Say what an input evaluated to (a notebook shows it as the cell's result)."""
        self.write(self.show_value(value))

    def show_value(self, value: object) -> str:
        """A value as the REPL prints it; a named signal with its last-cycle value."""
        text = write_string(value)
        if isinstance(value, Signal) and value.name and value.name in self.rt.names():
            try:
                with self.rt.lock:
                    now = self.rt.value(value.name)
            except GrlError as e:
                return f"{text} ({e.sentence() if hasattr(e, 'sentence') else e})"
            return f"{text} = {write_string(now)}"
        return text

    def _plan_states(self) -> dict[str, str]:
        """Each running plan's state description."""
        out = {}
        for name, is_plan in self.callees():
            try:
                if is_plan and self.rt.running(name):
                    out[name] = self.rt.plan_state(name)
            except GrlError:
                pass
        return out

    def _definitions(self) -> dict[str, object]:
        """The program's definitions and the Scheme globals, to tell what an input
        redefined: a signal by name, a procedure by identity."""
        signals = {d.name for d in self.rt.definitions()}
        defs: dict[str, object] = {f"signal {n}": True for n in signals}
        for n in self.rt.global_names():
            if n in signals or n.startswith("*"):
                continue
            try:
                defs[n] = self.rt.lookup(n)
            except GrlError:
                pass
        return defs

    def _changes(self, before: dict[str, object]) -> list[str]:
        """`redefined NAME` for each definition the last input changed that was there
        before it (a new name is not news)."""
        out = [f"redefined {n}" for n in self.rt.changed if f"signal {n}" in before]
        for key, value in self._definitions().items():
            if not key.startswith("signal ") and key in before and before[key] is not value:
                out.append(f"redefined {key}")
        return out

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
            loop = self.loop
            state = f"{loop.rate:.0f}/{loop.hz:g} Hz" if loop.running else "paused"
            parts = [state, f"cycle {self.rt.cycle}"]
            running = [n for n, _ in self.callees() if self.rt.running(n)]
            parts.append("running: " + (" ".join(running) if running else "-"))
            for name in self.watched:
                try:
                    v = toolbar_value(self.rt.value(name))
                except GrlError:
                    v = "?"
                parts.append(f"{name}={v}")
            if self.toolbar_error is not None:
                parts.append("error: " + _one_line(self.toolbar_error)[:60])
            self._toolbar = " " + " | ".join(parts)
        except GrlError:
            pass
        finally:
            self.rt.lock.release()
        return self._toolbar

    def completions(self) -> list[str]:
        """Every global name and signal name (for tab completion)."""
        return sorted(set(self.rt.global_names()) | set(self.rt.names()))

    def is_complete(self, text: str) -> bool:
        """Whether `text` can be evaluated now (a meta-command or balanced forms)."""
        from grl import IncompleteInput

        if text.strip().startswith(",") or not text.strip():
            return True
        try:
            read_all(text, "<repl>")
        except IncompleteInput:
            return False
        except GrlError:
            return True  # evaluating it reports the syntax error
        return True


def _ends_in_definition(text: str) -> bool:
    """Whether the last form is a definition (whose value, a signal, is not news)."""
    try:
        forms = read_all(text, "<repl>")
    except GrlError:
        return False
    head = getattr(forms[-1], "car", None) if forms else None
    return getattr(head, "name", "").startswith("define")


def _one_line(e: GrlError) -> str:
    return e.format().splitlines()[0] if e.format() else str(e)
