"""The Bridge: a host that runs a program on a ROS 2 robot, over one of the middlewares
of grl.bridge.middleware (zenoh-bridge unless told otherwise).

Each cycle reads the latest message of each input's topic and publishes the outputs
after the cycle. Because this moves real machines, the rules of SPEC §10.1 hold
whatever happens: the robot gets a zero command (every number 0, every boolean
false) when

- an input's topic has had no message for its `stale_ms` (reported once; the
  program's commands flow again when the messages do),
- an output is not finite (a MotorFault: the run stops, or the REPL pauses),
- a cycle fails, or the bridge closes (the end of a run, Ctrl-C, any exit),
- no cycle has published for a while (a paused REPL): then every 100 ms.

A malformed message (not CDR, the wrong type, the wrong length) never reaches the
program: it is counted, the first of each topic is reported, and the input keeps its
previous value (so a topic sending only bad messages goes stale). A message with no
valid reading (an all-NaN scan, one with no ranges, a NaN Range) is a failed sensor:
counted, and it does not refresh the input, which goes stale after its `stale_ms`
like a silent topic (reported then as a failed sensor).
"""

from __future__ import annotations

import difflib
import sys
import threading
import time
from collections.abc import Callable
from functools import partial
from typing import TYPE_CHECKING, TypeVar

from grl.errors import GrlError
from grl.reader import display_string

from . import messages
from .commanders import BridgeCommanders, and_list
from .convert import InputReader, OutputWriter
from .middleware import (
    COMMAND_QOS,
    SENSOR_QOS,
    Middleware,
    Publisher,
    Transport,
    check_node_name,
    close_within,
    is_transport,
    middleware_for,
    open_on,
)
from .pace import Pace
from .profile import InputMap, Profile, load_profile
from .session import ros_name, topic_key, zenoh_message
from .topics import Topic

if TYPE_CHECKING:
    from grl import Runtime

T = TypeVar("T")

HOLD_EVERY = 0.1  # seconds between zero commands while no cycle publishes


class Bridge:
    """Connects a Runtime to a robot: `profile` says which topic carries which input
    and output; `session_or_endpoints` is an open zenoh.Session or Transport (left open
    on close), endpoints to connect to (a string or a list), or {"connect": [...],
    "listen": [...]}. `middleware` (a name or an entry of grl.bridge.middleware) is what
    the robot speaks, zenoh-bridge by default; `domain` and `node_name` are grl's ROS
    domain and node name on the native middlewares. Checks the profile against the
    program before it opens anything. With `wait` (True, or at most that many seconds),
    a robot that is not up yet is waited for (reported once; then "no robot at ...")."""

    def __init__(
        self,
        runtime: Runtime,
        profile: Profile | str,
        session_or_endpoints: object,
        namespace: str = "",
        hz: float = 20.0,
        report: Callable[[str], None] | None = None,
        scout: bool = False,
        wait: bool | float = False,
        middleware: str | Middleware | None = None,
        domain: int = 0,
        node_name: str = "grl",
        shared: bool = False,
    ) -> None:
        self.rt = runtime
        self.shared = shared  # other commanders of its topics allowed (--shared)
        self.profile = profile if isinstance(profile, Profile) else load_profile(profile)
        self.namespace = namespace.strip("/")
        self.hz = hz
        self.report = report or (lambda text: print(text, file=sys.stderr, flush=True))
        self.topics: dict[str, Topic] = {}
        self.readers: dict[str, InputReader] = {}
        self.writers: dict[str, OutputWriter] = {}
        self.latest: dict[str, object] = {}
        self.sent = 0  # the program's commands published
        self.zeros = 0  # zero commands published
        self.blocked: GrlError | None = None  # a mapping that no longer fits the program
        self.stats: dict = {}
        self._publishers: dict[str, Publisher] = {}
        self._attached = False
        self._closed = False
        self._commanding = False  # nothing is sent before the listen for other commanders
        self.commanded: dict[str, str] = {}  # output -> its last command, as the status says
        self.pace = Pace()
        self._lock = threading.Lock()  # one publisher of a command at a time
        self._last_publish = time.monotonic()
        self._started = time.monotonic()
        self._bind()
        self.transport = self._open(
            session_or_endpoints,
            middleware,
            scout=scout,
            wait=None if wait is False or wait is None else self.report,
            wait_s=None if wait is True or wait is False else wait,
            domain=domain,
            namespace=self.namespace,
            node_name=check_node_name(node_name),
            report=self.report,
        )
        try:
            self._declare()
            self.commanders = BridgeCommanders(self.transport, self.report, shared)
            self.commanders.start(self._command_topics())
        except BaseException:
            self.close()
            raise
        self._commanding = True
        self._started = time.monotonic()  # an input's stale_ms counts from here, not the wait
        self._start_holding()

    def _open(
        self, spec: object, middleware: str | Middleware | None, **options: object
    ) -> Transport:
        """The transport the bridge runs on: a host's own (left open on close), or one it
        opens on `middleware` (zenoh-bridge unless said) from `spec`."""
        if is_transport(spec):
            self._owned = False
            return spec
        self._owned = True
        entry = (
            middleware
            if isinstance(middleware, Middleware)
            else middleware_for(middleware or "zenoh-bridge", {})
        )
        return open_on(entry, spec, **options)

    # --- the program and the profile -------------------------------------------------

    def _bind(self) -> None:
        rt, p = self.rt, self.profile
        inputs = {d.name: d.default for d in rt.definitions() if d.role == "input"}
        roles = {d.name: d.role for d in rt.definitions()}
        outputs = [n for n, r in roles.items() if r == "output"]
        readers, writers = {}, {}
        for kind, maps, have in (("input", p.inputs, list(inputs)), ("output", p.outputs, outputs)):
            for name, m in maps.items():
                role = roles.get(name)
                if role is not None and role != kind:
                    what = "a signal" if role == "signal" else f"an {role}"
                    raise GrlError(
                        f"the profile maps {name} as an {kind}, but the program "
                        f"defines it as {what}",
                        m.where,
                    )
                if role is None or (kind == "input" and name not in inputs):
                    close = difflib.get_close_matches(name, [n for n in have if n not in maps], n=1)
                    if close:
                        raise GrlError(
                            f"the program has no {kind} {name} (did you mean {close[0]}?)", m.where
                        )
                    continue  # a sensor this program does not use
                if isinstance(m, InputMap):
                    readers[name] = InputReader(m, inputs[name])
                else:
                    writers[name] = OutputWriter(m, rt.zero_value(name))
        if not writers:
            raise GrlError(
                f"the program defines none of the outputs of the profile "
                f"{p.name} ({', '.join(p.outputs) or 'none'}), so it cannot drive "
                "the robot"
            )
        rt.require_finite(*writers)
        self.readers, self.writers = readers, writers
        for name in list(self.latest):
            if name not in readers:
                del self.latest[name]

    def relink(self) -> None:
        """Bind the profile to the program again (after a redefinition). If it no longer
        fits, the robot gets zero commands until it does, and the error is raised."""
        try:
            self._bind()
        except GrlError as e:
            self.blocked = e
            raise
        self.blocked = None
        self._declare()

    def _declare(self) -> None:
        for r in self.readers.values():
            t = self.topics.get(r.map.topic)
            if t is None:
                t = self.topics[r.map.topic] = Topic(r.map.topic, r.map.msgtype, r.map.stale_ms)
            t.stale_s = min(t.stale_s, r.map.stale_ms / 1000.0)
        for t in self.topics.values():
            t.readers = [r for r in self.readers.values() if r.map.topic == t.topic]
            if t.subscriber is None and t.readers:
                t.subscriber = self._call(
                    self.transport.subscriber,
                    ros_name(t.topic, self.namespace),
                    t.msgtype,
                    # a best-effort reader takes reliable writers too
                    self.profile.qos.get(t.topic, SENSOR_QOS),
                    partial(self._receive, t),
                )
        for w in self.writers.values():
            key = topic_key(w.map.topic, self.namespace)
            if key not in self._publishers:
                self._publishers[key] = self._call(
                    self.transport.publisher,
                    ros_name(w.map.topic, self.namespace),
                    w.map.msgtype,
                    self.profile.qos.get(w.map.topic, COMMAND_QOS),
                )

    def _command_topics(self) -> dict[str, str]:
        """The outputs' topics: fully qualified ROS name -> key."""
        return {
            ros_name(w.map.topic, self.namespace): topic_key(w.map.topic, self.namespace)
            for w in self.writers.values()
        }

    def _another(self, name: str) -> bool:
        """Whether another commander drives the output's topic now (commanders.py)."""
        w = self.writers[name]
        key = topic_key(w.map.topic, self.namespace)
        return self.commanders.another(ros_name(w.map.topic, self.namespace), key)

    def _call(self, declare: Callable[..., T], *args: object) -> T:
        """`declare(*args)` of the transport, its own error class said as a GrlError."""
        try:
            return declare(*args)
        except GrlError:
            raise
        except Exception as e:  # the middleware's own error class
            raise GrlError(f"{self.transport.name} refused: {zenoh_message(e)}") from None

    def mapping(self) -> list[str]:
        """What travels where: `sonar <- scan (sensor_msgs/msg/LaserScan)`."""
        ns = f"{self.namespace}/" if self.namespace else ""
        return [f"{n} <- {ns}{r.map.topic} ({r.map.msgtype})" for n, r in self.readers.items()] + [
            f"{n} -> {ns}{w.map.topic} ({w.map.msgtype})" for n, w in self.writers.items()
        ]

    # --- messages in ---------------------------------------------------------------------

    def _receive(self, t: Topic, data: bytes) -> None:
        """A message of topic `t` (in the middleware's thread): its inputs, or a count."""
        values = t.receive(data, self._tell(t))
        if values is not None:
            self.latest.update(values)

    def _name(self, t: Topic) -> str:
        return topic_key(t.topic, self.namespace)

    def _tell(self, t: Topic) -> Callable[[str], None]:
        """Report a notice of topic `t`, named as the user knows it."""
        return lambda text: self.report(f"{self._name(t)}: {text}")

    def _source(self, name: str) -> Callable[[], object]:
        reader = self.readers[name]
        return lambda: self.latest.get(name, reader.default)

    def _stale(self, now: float) -> bool:
        """Whether an input has no fresh message (none yet, or none for its stale_ms);
        reports once when a topic has been quiet for stale_ms, and once when it is back."""
        any_stale = False
        for t in self.topics.values():
            if t.readers:
                any_stale = t.check(now, self._started, self._tell(t)) or any_stale
        return any_stale

    # --- commands out --------------------------------------------------------------------

    def _publish(self, name: str, value: object) -> None:
        """Publish one output's value after a cycle, unless the rules say zero."""
        now = time.monotonic()
        with self._lock:
            if self._closed:
                return
            self._last_publish = now
            try:
                if name == next(iter(self.writers)):  # a cycle published: its pace
                    self.pace.on_time(now, self.hz)
                another = self._another(name)
                if self._stale(now) or self.blocked is not None or another:
                    self._put_zero(name)
                    self.commanded[name] = "zero"
                    return
                self._put(name, self.writers[name].message(value))
            except BaseException:  # a non-finite value, a check or a send that failed: zero
                _quietly(lambda: self._put_zero(name))
                self.commanded[name] = "zero"
                raise
            self.commanded[name] = display_string(value)
            self.sent += 1

    def status_line(self) -> str:
        """How the run goes now: `20.0 Hz, late 1.2 ms, stale: none, base (rt-vector 0.5
        0.0), commanders: this bridge only` (the rate and the worst lateness over the
        last second)."""
        now = time.monotonic()
        stale = [  # no fresh message: the inputs that hold the robot at zero now
            self._name(t) for t in self.topics.values() if t.readers and t.quiet(now)
        ]
        parts = [
            self.pace.text(now, self.pace.first),
            "stale: " + (", ".join(stale) or "none"),
            # a copy: the hold thread may add an output while this is read
            *(f"{name} {text}" for name, text in dict(self.commanded).items()),
        ]
        others = list(dict.fromkeys(n for names in self.commanders.heard.values() for n in names))
        parts.append(
            "commanders: "
            + (f"this bridge and {and_list(others)}" if others else "this bridge only")
        )
        return ", ".join(parts)

    def zero(self) -> None:
        """Publish the zero command of every output (not before the bridge commands: a
        bridge that refuses to start sends nothing to a robot another commander drives)."""
        with self._lock:
            self._zero_all()

    def _zero_all(self) -> None:
        """Every output's zero, each tried even if another's send fails (the first such
        failure raised after)."""
        if self._closed or not self._commanding:
            return
        failed: Exception | None = None
        for name in self.writers:
            try:
                self._put_zero(name)
            except Exception as e:
                failed = failed or e
            self.commanded[name] = "zero"
        if failed is not None:
            raise failed

    def _put_zero(self, name: str) -> None:
        message = self.writers[name].zero_message()
        if message is None:
            return  # a string output has no zero to send
        self._put(name, message)
        self.zeros += 1

    def _put(self, name: str, message: object) -> None:
        w = self.writers[name]
        data = messages.encode(message, w.map.msgtype)
        self._publishers[topic_key(w.map.topic, self.namespace)].put(data)

    def _start_holding(self) -> None:
        self._stop_hold = threading.Event()
        self._holder = threading.Thread(target=self._hold, name="grl bridge hold", daemon=True)
        self._holder.start()

    def _hold(self) -> None:
        """While no cycle publishes (a paused REPL, a stalled host), zero every 100 ms."""
        while not self._stop_hold.wait(HOLD_EVERY):
            quiet = time.monotonic() - self._last_publish
            if quiet > max(0.25, 2.5 / self.hz):
                try:
                    self.zero()
                except Exception as e:  # the holder must not die silently
                    self.report(f"the bridge cannot send zero commands any more: {e}")
                    return  # the host closed the session under the bridge

    # --- running ---------------------------------------------------------------------------

    def step(self) -> None:
        """One cycle in simulated time, for a host that owns the loop (the REPL):
        inputs from the latest messages, the cycle, the outputs published."""
        for name in self.readers:
            if name in self.latest:
                self.rt.set_input(name, self.latest[name])
        try:
            self.rt.step()
            for name in self.writers:
                self._publish(name, self.rt.value(name))
        except BaseException:  # an error, or Ctrl-C in the middle of the cycle: every
            self.zero()  # output's zero, not only the one that failed
            raise

    def run(
        self,
        hz: float | None = None,
        seconds: float | None = None,
        stop: threading.Event | None = None,
    ) -> dict:
        """Run in real time at `hz` until `seconds` have passed or `stop` is set; leaves
        the robot with a zero command however it ends. Returns Runtime.run's figures."""
        self.hz = hz or self.hz
        if not self._attached:  # a batch run: the program does not change under it
            self._attached = True
            for name in self.readers:
                self.rt.on_input(name, self._source(name))
            for name in self.writers:
                self.rt.on_output(name, partial(self._publish, name))
        end = None if seconds is None else time.monotonic() + seconds

        def until(_rt) -> bool:
            return (stop is not None and stop.is_set()) or (
                end is not None and time.monotonic() >= end
            )

        try:
            self.stats = self.rt.run(hz=self.hz, until=until)
        finally:
            self.zero()
        return self.stats

    def close(self) -> None:
        """A zero command, then the subscriptions and (if the bridge opened it) the
        session closed. Safe to call twice."""
        if self._closed:
            return
        if hasattr(self, "_stop_hold"):  # no zero from the holder after the last one
            self._stop_hold.set()
            self._holder.join(timeout=2.0)
        with self._lock:  # the last command is this zero: no cycle publishes after it
            try:
                self._zero_all()
            except Exception as e:  # the subscriptions and the session are closed all the same
                self.report(f"the bridge could not send its last zero command: {e}")
            self._closed = True
        closes = [t.subscriber.undeclare for t in self.topics.values() if t.subscriber is not None]
        closes += [p.undeclare for p in self._publishers.values()]
        if self._owned and getattr(self, "transport", None) is not None:
            closes.append(self.transport.close)
        close_within("the bridge's connection", self.report, *closes)

    def __enter__(self) -> Bridge:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def summary(self) -> list[str]:
        """What the run did, as `grl bridge` prints it."""
        s, lines = self.stats, []
        if s:
            lines.append(
                f"ran {s['cycles']} cycles ({s['seconds']:.2f} s) at "
                f"{s['rate']:.1f} Hz (asked {self.hz:g}), lateness p99 "
                f"{s['lateness_p99'] * 1000:.1f} ms"
            )
        else:
            lines.append(f"ran {self.rt.cycle} cycles")
        for t in self.topics.values():
            if t.readers:
                lines.append(t.summary(self._name(t)))
        outs = ", ".join(topic_key(w.map.topic, self.namespace) for w in self.writers.values())
        lines.append(f"commands sent: {self.sent} to {outs}, zero commands: {self.zeros}")
        for key, names in self.commanders.others.items():
            lines.append(f"{key}: other commanders heard: {and_list(names)}")
        return lines


def _quietly(fn: Callable[[], object]) -> None:
    try:
        fn()
    except Exception:  # closing: nothing left to tell the user
        pass
