"""The grl channels of a running program, published each cycle to a file and a viewer.

    obs = Observer(rt, record="run.mcap", watch=["front"])   # or serve=("127.0.0.1", 8765)
    rt.step(); obs.publish()                                 # after every cycle
    obs.close()

Channels (the same live and in a file; docs/observe.md):
  /grl/inputs/NAME, /grl/outputs/NAME, /grl/signals/NAME   {"cycle", "time", "value"}
  /grl/plans     each action and plan: running or not, and where it is
  /grl/plans/NAME        one action or plan: {"cycle", "time", "running", "state", "state_id"}
  /grl/arbitration/NAME  an arbitration: {"cycle", "time", "winner", "position"}
  /grl/log       redefinitions, errors, plan starts and stops (foxglove.Log)
A host adds its own (the simulator's robot and world: grl/observe/scene.py).

The host calls `publish()` after each cycle, holding the runtime's lock, so every
value comes from one cycle. It reads the cycle in one call (`Runtime.sampler`) and
gathers payloads (grl/observe/encode.py); the file's writer process encodes them, and
the server encodes only what a viewer subscribed, once for both: the file gets the
viewer's message as it is. A viewer that does not read costs messages, never a wait.
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Callable, Iterable
from operator import itemgetter
from typing import Any

import numpy as np

from grl import Arbitration
from grl.errors import GrlError

from .encode import CYCLE, encode, kind_of, make_channel, opened, plans_body, plans_message
from .sinks import FileSink, ServerSink
from .values import schema_of, type_name, value_encoder
from .writer import raw_log, typed_log

_ids = itertools.count(1)


class Topic:
    """One channel: a kind (encode.py), in the file and on the server. It keeps its last
    payload so that a viewer subscribing late gets the current state at once, and counts
    the messages that went out to a viewer (`sent`: the latch, sinks.ServerSink, tells
    by it whether a new subscriber has the last one).

    A message is encoded once for both sinks: when a viewer takes this channel, the
    message made for it goes to the file as it is (a bytes kind's; encode.py), and the
    writer process only writes it; otherwise the file gets the payload and its writer
    encodes it."""

    sent = 0

    def __init__(self, observer: Observer, kind: str, topic: str, spec: object = None) -> None:
        self.id = next(_ids)
        self.kind = kind
        self.topic = topic
        self.file = observer.file
        self.batch = self.file.batch if self.file is not None else None  # appended to
        self.live = None
        self.shared = False  # the file takes the message a viewer got (a kind of bytes)
        if observer.server is not None:
            self.live = make_channel(kind, topic, spec, observer.server.context)
            self.lock = observer.server.lock  # a send and the latch's resend, one at a time
            self.shared = kind_of(kind).bytes
            # the SDK's log of a channel (a kind of bytes: without Channel.log's checks)
            self.raw: Callable[[Any, int, None], None] = (
                raw_log(self.live) if self.shared else typed_log(self.live)
            )
        if self.file is not None:
            self.file.add(("open", self.id, opened(kind), topic, spec))
        self.last: tuple | None = None  # (payload, log_time)
        self.closed = False
        observer.topics[topic] = self

    def log(self, payload: tuple, log_time: int) -> None:
        message = self.send(payload, log_time) if self.live is not None else None
        if self.batch is not None:  # sent when the Observer flushes, after the cycle
            if message is not None and self.shared:  # encoded: the writer writes it as is
                self.batch.append((-self.id, log_time, message))
            else:
                self.batch.append((self.id, log_time, payload))

    def send(self, payload: tuple, log_time: int) -> object | None:
        """To the viewers only (and kept for one that subscribes later): the message
        sent, or None when no viewer takes this channel."""
        if self.live is None:
            self.last = (payload, log_time)
            return None
        with self.lock:
            self.last = (payload, log_time)
            if self.live.has_sinks():
                message = self.encode(payload)
                self.raw(message, log_time, None)
                self.sent += 1
                return message
        return None

    def encode(self, payload: tuple) -> object:
        return encode(self.kind, payload)

    def resend(self) -> None:
        """Send the last message again, to the viewers only."""
        if self.last is not None and self.live is not None:
            self.raw(self.encode(self.last[0]), self.last[1], None)

    def close(self) -> None:
        if self.closed:  # a channel whose type changed is closed once, not again as unused
            return
        self.closed = True
        if self.file is not None:
            self.file.add(("close", self.id))
        if self.live is not None:
            self.live.close()


class ValueTopic(Topic):
    """A named signal's value each cycle, as JSON with a JSON schema of its type."""

    def __init__(self, observer: Observer, topic: str, name: str, value: object) -> None:
        self.name = name
        self.key = _key(value)
        schema = {
            "type": "object",
            "title": f"grl.{type_name(value)}",
            "properties": {
                "cycle": {"type": "integer"},
                "time": {"type": "number"},
                "value": schema_of(value),
            },
            "required": ["cycle", "time", "value"],
        }
        self._encode = value_encoder(schema)
        super().__init__(observer, "value", topic, schema)

    def encode(self, payload: tuple) -> bytes:
        return self._encode(*payload)  # (cycle, time, the value as the sampler reads it)


class PlansTopic(Topic):
    """/grl/plans: its rows made into JSON again only when they change (the Observer
    makes a new list of rows then, and keeps the same one while they stay)."""

    _rows: list | None = None
    _body = ""

    def encode(self, payload: tuple) -> bytes:
        cycle, t, rows = payload
        if rows is not self._rows:
            self._rows, self._body = rows, plans_body(rows)
        return plans_message(cycle, t, self._body)


def _key(value: object) -> str:
    return json.dumps(schema_of(value), sort_keys=True)


class Observer:
    """Publishes a runtime's cycles on the grl channels. A host that runs no program
    (`grl robot`) passes `rt=None` and its period `dt`, adds its own channels, and
    gives each cycle's number and time to `publish`."""

    def __init__(
        self,
        rt=None,
        *,
        record: str | None = None,
        serve: tuple[str, int] | None = None,
        watch: Iterable[str] = (),
        program: str | None = None,
        host: str = "",
        dt: float | None = None,
    ) -> None:
        if rt is not None:
            dt = rt.dt
        elif dt is None:
            raise TypeError("Observer: a host without a runtime gives its period, dt")
        self.rt = rt
        self.dt: float = dt
        self.cycles = 0  # published so far (a host without a runtime)
        self.time = 0.0  # of the last cycle published (a host without a runtime)
        self.topics: dict[str, Topic] = {}
        self.extras: list[Callable[[int, float, int], None]] = []  # a host's own channels
        self.watched: list[str] = []
        self._step = None
        self._values: list[ValueTopic] = []
        self._callees: list[tuple[str, bool]] = []
        self._sample: Callable[[], tuple] = tuple
        self._plans: tuple | None = None  # the plans' (running, state) last published
        self._rows: list[tuple] = []
        self._running: dict[str, bool] = {}
        self._callee_topics: dict[str, Topic] = {}  # /grl/plans/NAME
        self._callee_last: dict[str, tuple[bool, str]] = {}  # what each one last said
        self._state_ids: dict[str, dict[str, int]] = {}  # each one's states, numbered
        self._arbitrations: list[tuple[Topic, Arbitration, list[int]]] = []  # their topics
        self._behaviors: Callable[[], tuple] | None = None  # reads the behaviors' values
        self._level_of: Callable[[tuple], object] = itemgetter(0)  # a behavior's activation
        self._levels: tuple | None = None  # the behaviors' activations last cycle
        self._winners: dict[str, int] = {}
        self.file = FileSink(record, self._metadata(program, host)) if record else None
        if self.file is not None and self._source:
            self.file.add(("metadata", "grl.source", self._source))
        self.server: ServerSink | None = None
        if serve:
            try:
                self.server = ServerSink(*serve, topics=self.topics)
            except GrlError:
                if self.file is not None:
                    self.file.close()
                raise
        self.plans = PlansTopic(self, "plans", "/grl/plans") if rt is not None else None
        self.logs = Topic(self, "log", "/grl/log")
        self.watch(*watch)

    def _metadata(self, program: str | None, host: str) -> dict[str, str]:
        """The record `grl`: what a replay needs, and which program made the file."""
        from .program import digest, program_files

        inputs = self._names("input") if self.rt is not None else []
        meta = {"dt": repr(self.dt), "host": host, "inputs": json.dumps(inputs)}
        self._source: dict[str, str] = {}  # the record `grl.source`: each file's text
        if program:
            meta["program"] = program
            try:
                files = program_files(program)
            except (OSError, GrlError):
                return meta
            meta["digest"] = digest(files)
            meta["files"] = json.dumps([p for p, _ in files])
            self._source = dict(files)
        return meta

    # --- what is published -------------------------------------------------------------

    def watch(self, *names: str) -> None:
        """Publish these signals on /grl/signals/NAME too (from the next cycle)."""
        for n in names:
            if self.rt is None:
                raise GrlError(f"cannot watch {n}: this host runs no program")
            if n not in self.rt.names():
                raise GrlError(f"cannot watch {n}: no signal has that name")
            if n not in self.watched:
                self.watched.append(n)
        self._step = None  # look again at the next cycle

    def unwatch(self, *names: str) -> None:
        """Stop publishing these signals (all of them, without names)."""
        self.watched = [n for n in self.watched if names and n not in names]
        self._step = None

    def _names(self, role: str) -> list[str]:
        return [d.name for d in self.rt.definitions() if d.role == role]

    def _relink(self) -> None:
        """The program changed (or the watch list): find its channels again."""
        rt = self.rt
        self._step = rt.generation
        wanted = (
            [(f"/grl/inputs/{n}", n) for n in self._names("input")]
            + [(f"/grl/outputs/{n}", n) for n in self._names("output")]
            + [(f"/grl/signals/{n}", n) for n in self.watched if n in rt.names()]
        )
        keep = []
        for topic, name in wanted:
            try:
                v = rt.value(name)
            except GrlError:  # defined since the last cycle: found at the next one
                self._step = None
                continue
            old = self.topics.get(topic)
            if isinstance(old, ValueTopic) and old.key == _key(v):
                keep.append(old)
                continue
            if old is not None:  # its type changed: a new channel with the new schema
                old.close()
            keep.append(ValueTopic(self, topic, name, v))
        for t in self._values:
            if t not in keep:
                t.close()
                if self.topics.get(t.topic) is t:
                    del self.topics[t.topic]
        self._values = keep
        self._callees = _callees(rt)
        self._relink_callees_and_arbitrations()
        names, plans = [t.name for t in keep], [n for n, _ in self._callees]
        self._sample = rt.sampler(names, plans, vector=_untracked)
        self._plans = None  # the rows go out again at the next cycle
        if self.file is not None:  # the order of the values in each cycle's record
            self.file.add(("values", [t.id for t in keep], self._plans_topic().id))

    def _relink_callees_and_arbitrations(self) -> None:
        """/grl/plans/NAME for each action and plan, /grl/arbitration/NAME for each
        arbitration: kept across a relink while their names stay, closed when they go."""
        rt = self.rt
        wanted = {f"/grl/plans/{n}": n for n, _ in self._callees}
        arbitrations = rt.arbitrations()
        behaviors = sorted({b for a in arbitrations for b in a.behaviors})
        if behaviors:
            try:  # a behavior's value is a group: which of its fields is the activation
                value = rt.value(behaviors[0])
                self._level_of = itemgetter(value.fields.index("activation-level"))
            except GrlError:  # not computed yet: looked at again at the next cycle
                arbitrations, self._step = [], None
            except (AttributeError, ValueError):  # not a behavior after all
                arbitrations = []
        old: dict[str, Topic | None] = {t.topic: t for t in self._callee_topics.values()}
        old.update({t.topic: t for t, _, _ in self._arbitrations})
        self._callee_topics = {
            name: old.pop(topic, None) or Topic(self, "plan", topic)
            for topic, name in wanted.items()
        }
        self._arbitrations = []
        for a in arbitrations:
            topic = f"/grl/arbitration/{a.name}"
            kept = old.pop(topic, None) or Topic(self, "arbitration", topic)
            self._arbitrations.append((kept, a, [behaviors.index(b) for b in a.behaviors]))
        for t in old.values():
            if t is not None:
                t.close()
                self.topics.pop(t.topic, None)
        self._behaviors = rt.sampler(behaviors) if self._arbitrations else None
        self._callee_last, self._winners = {}, {}  # each says where it is again
        self._levels = None

    def _publish_callees(self, cycle: int, t: float, ns: int) -> None:
        """A message on /grl/plans/NAME when that action or plan starts, stops or moves."""
        for name, _, running, state in self._rows:
            if self._callee_last.get(name) == (running, state):
                continue
            self._callee_last[name] = (running, state)
            ids = self._state_ids.setdefault(name, {})
            state_id = ids.setdefault(state, len(ids))
            self._callee_topics[name].log((cycle, t, running, state, state_id), ns)

    def _publish_arbitrations(self, cycle: int, t: float, ns: int) -> None:
        """A message on /grl/arbitration/NAME when its winner changes. A winner follows
        from the behaviors' activations alone, so a cycle that changed none of them
        costs reading them and one comparison."""
        assert self._behaviors is not None
        levels = tuple(map(self._level_of, self._behaviors()))
        try:
            if levels == self._levels:
                return
        except ValueError:  # an activation that is no single number: looked at every cycle
            pass
        self._levels = levels
        for topic, a, where in self._arbitrations:
            position = a.winner([levels[i] for i in where])
            if self._winners.get(a.name) != position:
                self._winners[a.name] = position
                winner = a.behaviors[position] if position >= 0 else ""
                topic.log((cycle, t, winner, position), ns)

    @property
    def now(self) -> float:
        """The time of the last cycle."""
        return self.rt.time if self.rt is not None else self.time

    def publish(self, cycle: int | None = None, time: float | None = None) -> None:
        """Publish the cycle that just ran (a host without a runtime says which, and
        when: its number from 0 and its time in seconds)."""
        rt = self.rt
        if rt is None:
            if cycle is None or time is None:
                raise TypeError("Observer.publish: a host without a runtime gives cycle, time")
            self.cycles, self.time = cycle + 1, time
            ns = round(time * 1e9)
            for extra in self.extras:
                extra(cycle, time, ns)
            if self.file is not None and len(self.file.batch) >= self.file.BATCH:
                self.file.flush()
            return
        if rt.generation != self._step:
            self._relink()
        try:
            sample = self._sample()
        except GrlError:  # the last cycle ran the program before a redefinition (a host
            self._step = None  # that does not hold rt.lock): from the next cycle on
            return
        cycle, t = rt.cycle - 1, rt.time
        ns = round(t * 1e9)
        rows = None  # in the file: unchanged since the last cycle
        if self._callees:
            plans = sample[len(self._values) :]
            if plans != self._plans:
                self._plans = plans
                rows = self._rows = self._plan_rows(plans, cycle)
        elif self._plans is None:
            self._plans = ()
            rows = self._rows = []
        shared = self._serve(cycle, t, ns, sample) if self.server is not None else None
        if self.file is not None:  # the values first, then the plans (which it skips)
            if shared is None:
                self.file.batch.append((CYCLE, ns, cycle, t, sample, rows))
            else:  # what the viewers got, which the writer need not make again
                self.file.batch.append((CYCLE, ns, cycle, t, sample, rows, shared))
        if rows is not None and self._callee_topics:
            self._publish_callees(cycle, t, ns)
        if self._behaviors is not None:
            self._publish_arbitrations(cycle, t, ns)
        for extra in self.extras:
            extra(cycle, t, ns)
        if self.file is not None and len(self.file.batch) >= self.file.BATCH:
            self.file.flush()

    def _serve(self, cycle: int, t: float, ns: int, sample: tuple) -> tuple | None:
        """Each value and /grl/plans to the viewers (kept even if no viewer takes it: it
        is latched). The messages sent, in the order of a cycle's record (the values,
        then /grl/plans; None for each that no viewer took), or None if none was."""
        sent: list | None = None  # made at the first message a viewer took
        n = len(self._values)
        for i, topic, v in zip(range(n), self._values, sample):
            message = topic.send((cycle, t, v), ns)
            if message is not None:
                sent = sent or [None] * (n + 1)
                sent[i] = message
        message = self._plans_topic().send((cycle, t, self._rows), ns)
        if message is not None:
            sent = sent or [None] * (n + 1)
            sent[n] = message
        return None if sent is None else tuple(sent)

    def _plans_topic(self) -> Topic:
        """/grl/plans, which an observer of a runtime has (the only one that relinks)."""
        if self.plans is None:
            raise TypeError("Observer: /grl/plans is a runtime's")
        return self.plans

    def _plan_rows(self, plans: tuple, cycle: int) -> list[tuple]:
        """The /grl/plans rows, and a log line for each start and stop."""
        rows = []
        for (name, is_plan), (running, state) in zip(self._callees, plans):
            if not is_plan:
                state = f"{name}: running" if running else f"{name}: idle"
            rows.append((name, is_plan, running, state))
            if self._running.get(name, False) != running:
                self._running[name] = running
                self.log(f"{name} {'started' if running else 'stopped'}", cycle=cycle)
        return rows

    def log(self, text: str, level: str = "info", cycle: int | None = None) -> None:
        """A line on /grl/log (level info, warning or error): a redefinition, an error,
        a plan's start or stop."""
        t = self.now if cycle is None else cycle * self.dt
        self.logs.log((t, level, text), round(t * 1e9))

    def error(self, e: GrlError) -> None:
        self.log(e.format(), level="error")

    def wait_for_viewer(self) -> None:
        if self.server is not None:
            self.server.wait_for_viewer()

    def close(self) -> None:
        """Finish the file and stop the server."""
        file, server, self.file, self.server = self.file, self.server, None, None
        try:
            if file is not None:
                cycles = self.rt.cycle if self.rt is not None else self.cycles
                file.close({"cycles": str(cycles)})
        finally:
            if server is not None:
                server.close()


def _callees(rt) -> list[tuple[str, bool]]:
    """Every action and plan of the running program: (name, is a plan)."""
    out = []
    for name in rt.names():
        try:
            rt.running(name)
        except GrlError:
            continue
        try:
            rt.plan_state(name)
            out.append((name, True))
        except GrlError:
            out.append((name, False))
    return out


def _untracked(a: np.ndarray) -> tuple | list:
    """A vector as the recording keeps it until its batch is sent: a tuple of numbers,
    cheap to pickle and, holding no container, left alone by the garbage collector."""
    return tuple(a.tolist()) if a.ndim == 1 else a.tolist()
