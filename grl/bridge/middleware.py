"""The middlewares grl speaks ROS 2 over: one entry each in MIDDLEWARES (docs/bridge.md).

A middleware is opened into a `Transport`, one connection of grl to a ROS 2 graph;
the Bridge and the robot server speak only to that. Adding a middleware is one entry:

    register(Middleware("mine", "what it is", ("rmw_mine_cpp",), open_mine))

where `open_mine(**options)` returns a Transport. The options every entry is opened
with (keywords): `connect`, `listen` (endpoint lists), `scout` (multicast scouting),
`wait` (None, or a callable told once while the other side is not up yet),
`wait_s` (None, or the most seconds to wait before "no robot at ..."), `domain` (the
ROS domain id), `namespace` (the node's, "" or "robot1"), `node_name`, `report` (where
the transport's own notices go), and `session` (a host's open zenoh.Session to use
instead of opening one, or None). An entry uses those that mean something to it and
takes the others as `**options` (a future option reaches every entry unharmed). Each
entry's module is imported only when it is opened, so neither the command line nor
`import grl.bridge` needs the middleware's packages.
"""

from __future__ import annotations

import os
import re
import threading
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from importlib import import_module
from typing import Protocol, TypeGuard

from grl.errors import GrlError
from grl.table import Table


@dataclass(frozen=True)
class Qos:
    """The ROS 2 QoS of one publisher or subscription: KEEP_LAST `depth`, VOLATILE
    unless `transient_local`, RELIABLE or BEST_EFFORT."""

    reliable: bool = True
    transient_local: bool = False
    depth: int = 10


COMMAND_QOS = Qos(reliable=True, depth=10)  # ROS's default QoS: commands, odometry
SENSOR_QOS = Qos(reliable=False, depth=5)  # ROS's sensor data QoS: scans


class Publisher(Protocol):
    def put(self, data: bytes) -> None: ...
    def undeclare(self) -> None: ...


class Subscriber(Protocol):
    def undeclare(self) -> None: ...


class Transport(Protocol):
    """One open connection of grl to a ROS 2 graph. Topics are fully qualified ROS names
    (`/robot1/cmd_vel`), types ROS names (`geometry_msgs/msg/Twist`), data the CDR bytes
    with their 4-byte encapsulation header."""

    name: str

    def publisher(self, topic: str, msgtype: str, qos: Qos) -> Publisher: ...

    def subscriber(
        self, topic: str, msgtype: str, qos: Qos, callback: Callable[[bytes], None]
    ) -> Subscriber:
        """`callback(data)` runs in the middleware's thread for each message; the
        transport keeps anything it raises from reaching the middleware."""
        ...

    def publishers_of(self, topic: str) -> list[str]:
        """Other processes' publishers of `topic` this transport can see (their nodes'
        names), for the two-commanders fault."""
        ...

    def close(self) -> None: ...


@dataclass(frozen=True)
class Middleware:
    """One entry of MIDDLEWARES: `--middleware NAME`."""

    name: str
    summary: str  # one line for --help and docs
    rmw: tuple[str, ...]  # the RMW_IMPLEMENTATION values that mean it
    open: Callable[..., Transport]  # open(**options) -> Transport (the module docstring)
    endpoint: str | None = None  # connected to when no --connect/--listen is given
    robot_listens: bool = False  # `grl robot` listens on `endpoint` rather than connecting
    domains: bool = True  # ROS domains mean something on it (--domain, ROS_DOMAIN_ID)
    nodes: bool = True  # grl is a ROS node on it (--node-name)


def lazy(module: str, function: str = "open_transport") -> Callable[..., Transport]:
    """An entry's `open` that imports `module` only when it is called."""

    def open_transport(**options: object) -> Transport:
        return getattr(import_module(module), function)(**options)

    open_transport.__qualname__ = f"{module}.{function}"
    return open_transport


TABLE = Table[Middleware]("middleware", replace=True)
"""The middlewares (grl/table.py): `register(entry)` adds an entry, or replaces the one of
its name in its place."""

MIDDLEWARES: dict[str, Middleware] = TABLE.entries
DEFAULT = "zenoh-bridge"  # what grl spoke before there was a choice

register = TABLE.add


register(
    Middleware(
        "zenoh-bridge",
        "ROS 2 topics as zenoh-bridge-ros2dds puts them on Zenoh (keys cmd_vel, robot1/scan)",
        (),
        lazy("grl.bridge.session"),
        endpoint="tcp/127.0.0.1:7447",
        robot_listens=True,
        domains=False,
        nodes=False,
    )
)
register(
    Middleware(
        "rmw_zenoh",
        "ROS 2's own Zenoh middleware (rmw_zenoh_cpp): grl is a ROS node, through a Zenoh router",
        ("rmw_zenoh_cpp",),
        lazy("grl.bridge.rmw_zenoh"),
        endpoint="tcp/localhost:7447",
    )
)
register(
    Middleware(
        "dds",
        "ROS 2 on DDS (Cyclone DDS; Humble, Jazzy and later): grl is a ROS node, no bridge",
        ("rmw_cyclonedds_cpp", "rmw_fastrtps_cpp", "rmw_fastrtps_dynamic_cpp", "rmw_connextdds"),
        lazy("grl.bridge.dds"),
    )
)


def names() -> str:
    return ", ".join(MIDDLEWARES)


def middleware_for(arg: str | None, environ: Mapping[str, str] = os.environ) -> Middleware:
    """The entry of `--middleware ARG`; without it the one RMW_IMPLEMENTATION names; without
    that zenoh-bridge."""
    if arg is not None:
        entry = MIDDLEWARES.get(arg)
        if entry is None:
            raise GrlError(f"--middleware {arg}: grl speaks {names()}")
        return entry
    rmw = environ.get("RMW_IMPLEMENTATION", "").strip()
    if not rmw:
        return MIDDLEWARES[DEFAULT]
    for entry in MIDDLEWARES.values():
        if rmw in entry.rmw:
            return entry
    known = ", ".join(r for e in MIDDLEWARES.values() for r in e.rmw)
    raise GrlError(
        f"RMW_IMPLEMENTATION={rmw} is not a middleware grl speaks (it knows {known}); "
        f"give --middleware ({names()})"
    )


MAX_DOMAIN = 232  # the largest ROS domain id DDS maps to ports on every platform


def domain_for(arg: int | None, environ: Mapping[str, str] = os.environ) -> int:
    """`--domain N`, else ROS_DOMAIN_ID, else 0; an error for anything but 0..232."""
    if arg is not None:
        where, value = "--domain", str(arg)
    else:
        where, value = "ROS_DOMAIN_ID", environ.get("ROS_DOMAIN_ID", "").strip()
        if not value:
            return 0
    if not value.isdigit() or int(value) > MAX_DOMAIN:
        raise GrlError(f"{where} {value}: a ROS domain id is a whole number from 0 to {MAX_DOMAIN}")
    return int(value)


_NODE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def check_node_name(name: str) -> str:
    """A ROS 2 node name (letters, digits and _, not starting with a digit), or an error."""
    if not _NODE.match(name):
        raise GrlError(
            f"{name!r} is not a ROS 2 node name (letters, digits and _, not starting with a digit)"
        )
    return name


def open_transport(middleware: str | Middleware = DEFAULT, **options: object) -> Transport:
    """Open `middleware` (an entry or its name) with the options of the module docstring."""
    entry = middleware if isinstance(middleware, Middleware) else middleware_for(middleware, {})
    return entry.open(**options)


CLOSE_S = 5.0  # how long closing a connection may take before the process goes on without it
# what did not close in time: grl's command line then ends the process at once (grl.cli.run)
abandoned: list[str] = []


def close_within(
    what: str,
    report: Callable[[str], None],
    *closes: Callable[[], object],
    seconds: float | None = None,
) -> bool:
    """Run `closes` in order, each quietly (closing: nothing left to tell), on a thread
    of their own, waiting at most `seconds` (CLOSE_S): a middleware library whose shutdown
    never returns must not keep a stopped robot's process from ending. True if all ended
    in time; else `what` is reported and kept in `abandoned`. Whatever must reach the robot
    (a bridge's zero command) is sent before: only the connection's tidying is left."""

    def run() -> None:
        for close in closes:
            try:
                close()
            except Exception:  # closing: nothing left to tell
                pass

    thread = threading.Thread(target=run, name=f"grl closing {what}", daemon=True)
    thread.start()
    seconds = CLOSE_S if seconds is None else seconds
    thread.join(seconds)
    if not thread.is_alive():
        return True
    abandoned.append(what)
    report(f"{what} did not close within {seconds:g} s (the middleware hangs): left behind")
    return False


def is_transport(x: object) -> TypeGuard[Transport]:
    """Whether `x` is a Transport already (a host's), not a zenoh.Session or endpoints."""
    return hasattr(x, "publishers_of")


def open_on(entry: Middleware, spec: object, **options: object) -> Transport:
    """The transport of `entry` on a host's zenoh.Session or on endpoints: a string, a
    list, or {"connect": [...], "listen": [...]} (a Bridge's `session_or_endpoints`)."""
    if hasattr(spec, "declare_subscriber"):  # the host's Zenoh session, left open
        return entry.open(session=spec, **options)
    if isinstance(spec, str):
        spec = [spec]
    if isinstance(spec, Mapping):
        unknown = set(spec) - {"connect", "listen"}
        if unknown:
            raise GrlError(f"endpoints are given as connect and listen, not {sorted(unknown)}")
        connect, listen = list(spec.get("connect", ())), list(spec.get("listen", ()))
    elif isinstance(spec, Sequence):
        connect, listen = list(spec), []
    else:
        raise GrlError(f"a bridge needs a zenoh.Session, a Transport or endpoints, not {spec!r}")
    return entry.open(connect=connect, listen=listen, session=None, **options)
