"""Zenoh sessions, and the zenoh-bridge middleware: ROS 2 topics as zenoh-bridge-ros2dds
names them on Zenoh.

A topic `/cmd_vel` is the key `cmd_vel`; under a namespace `robot1` it is
`robot1/cmd_vel`, so several robots share one network; the payload is the CDR message,
nothing attached. A session connects to or listens on the endpoints it is given and
nothing else: multicast scouting is off unless asked for, and with no `listen`
endpoint it opens no port.

`zenoh` is imported only here, and only when a session is opened, so the rest of
grl runs without the `ros` extra.
"""

from __future__ import annotations

import json
import re
import time
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from grl.errors import GrlError

from .presence import Presence

if TYPE_CHECKING:
    import zenoh

DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"
EXTRA = "the ROS 2 bridge needs the ros extra: pip install 'grl[ros]'"

_ENDPOINT = re.compile(
    r"^(tcp|udp|tls|quic|ws)/(\[[0-9A-Fa-f:.]+\]|[^/\[\]:?#]+):(\d{1,5})"
    r"([?#].*)?$|^(unixsock-stream|serial)/[^?#]+([?#].*)?$"
)
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*$")


def zenoh_module():  # the module, imported only when a session is opened
    """The zenoh package, or a one-line error saying how to install it."""
    try:
        import zenoh
    except ImportError:
        raise GrlError(EXTRA) from None
    return zenoh


def check_endpoint(text: str) -> str:
    """`text` if it is a Zenoh endpoint such as tcp/127.0.0.1:7447, else an error."""
    m = _ENDPOINT.match(text)
    if not m or (m.group(3) is not None and not 0 < int(m.group(3)) < 65536):
        raise GrlError(
            f"{text!r} is not a Zenoh endpoint: write PROTOCOL/HOST:PORT, "
            f"for example {DEFAULT_ENDPOINT}"
        )
    return text


def check_topic(name: str) -> str:
    """A ROS 2 topic name without its leading slash, or an error saying why not."""
    bare = name[1:] if name.startswith("/") else name
    if not _NAME.match(bare):
        raise GrlError(
            f"{name!r} is not a ROS 2 topic name (letters, digits and _ in parts separated by /)"
        )
    return bare


def topic_key(topic: str, namespace: str = "") -> str:
    """The Zenoh key of a topic under a namespace: `robot1/cmd_vel`."""
    ns = namespace.strip("/")
    if ns:
        check_topic(ns)
    key = check_topic(topic)
    return f"{ns}/{key}" if ns else key


def ros_name(topic: str, namespace: str = "") -> str:
    """The fully qualified ROS name of a topic under a namespace: `/robot1/cmd_vel`."""
    return "/" + topic_key(topic, namespace)


def open_session(
    connect: Sequence[str] = (),
    listen: Sequence[str] = (),
    scout: bool = False,
    wait: Callable[[str], None] | None = None,
    wait_s: float | None = None,
) -> zenoh.Session:
    """A Zenoh session on exactly these endpoints (multicast scouting only if `scout`).

    A session that listens is a peer, the hub of a small network: it routes between
    the sessions that connect to it. One that only connects is a client, which reaches
    everything its router or peer reaches, and reconnects when that comes back. A
    client cannot open before its endpoint is up: without `wait` that is an error;
    with it, `wait(sentence)` is called once and the opening retried until it works,
    for at most `wait_s` seconds if given (then no_robot's error)."""
    zenoh = zenoh_module()
    mode = "client" if connect and not listen else "peer"
    config = zenoh_config(mode, connect, listen, scout)
    told = False
    end = None if wait_s is None else time.monotonic() + wait_s
    while True:
        try:
            return zenoh.open(config)
        except zenoh.ZError as e:
            if wait is None or not str(e).startswith("Unable to connect"):
                raise GrlError(f"cannot open the Zenoh session: {zenoh_message(e)}") from None
        left = None if end is None else end - time.monotonic()
        if left is not None and left <= 0:
            raise no_robot(connect)
        if not told:
            bound = "" if wait_s is None else f", up to {wait_s:g} s"
            wait(f"waiting for {' '.join(connect)} (is the robot or router up?{bound})")
            told = True
        time.sleep(0.5 if left is None else min(0.5, left))


def zenoh_config(
    mode: str, connect: Sequence[str], listen: Sequence[str], scout: bool, **more: str
) -> zenoh.Config:
    """A Zenoh configuration on exactly these endpoints (each checked first), multicast
    scouting only if `scout`, and `more` keys (`timestamping/enabled="true"`) as JSON5."""
    zenoh = zenoh_module()
    for e in [*connect, *listen]:
        check_endpoint(e)
    config = zenoh.Config()
    settings = {
        "mode": json.dumps(mode),
        "connect/endpoints": json.dumps(list(connect)),
        "listen/endpoints": json.dumps(list(listen)),
        "scouting/multicast/enabled": "true" if scout else "false",
        **more,
    }
    try:
        for key, value in settings.items():
            config.insert_json5(key, value)
    except zenoh.ZError as e:
        raise GrlError(f"cannot configure the Zenoh session: {zenoh_message(e)}") from None
    return config


def no_robot(connect: Sequence[str]) -> GrlError:
    """What a host says when the robot did not answer within its wait."""
    return GrlError(f"no robot at {' '.join(connect)}: is it up?")


def zenoh_message(e: Exception) -> str:
    """A Zenoh error without the Rust source locations it carries."""
    text = re.sub(r" at /\S+\.rs:\d+\.?", "", str(e))
    m = re.search(r'msg: "(.*?)"', text)  # a configuration error wraps the sentence
    return (m.group(1) if m else text).strip()


class ZenohBridge:
    """The zenoh-bridge transport (grl.bridge.middleware.Transport) on a Zenoh session,
    closed with the transport only if `owned`."""

    name = "zenoh-bridge"

    def __init__(self, session: zenoh.Session, owned: bool = False) -> None:
        self.session = session
        self.owned = owned
        self.failed = 0  # messages whose delivery raised (the callback's own bug)
        self.presence: Presence | None = None  # the other publishers heard (presence.py)

    def publisher(self, topic: str, msgtype: str, qos: object) -> _Named:
        # each sample names this session, so another grl sees who commands (presence.py)
        return _Named(self.session.declare_publisher(topic_key(topic)), self._presence())

    def subscriber(
        self, topic: str, msgtype: str, qos: object, callback: Callable[[bytes], None]
    ) -> zenoh.Subscriber:
        def got(sample: zenoh.Sample) -> None:
            try:
                callback(bytes(sample.payload.to_bytes()))
            except Exception:  # nothing may raise into Zenoh's thread
                self.failed += 1

        return self.session.declare_subscriber(topic_key(topic), got)

    def publishers_of(self, topic: str) -> list[str]:
        """The other sessions heard publishing on the topic's key within the last
        presence.WINDOW seconds (the first call starts listening: see presence.py)."""
        return self._presence().publishers_of(topic_key(topic))

    def _presence(self) -> Presence:
        if self.presence is None:
            self.presence = Presence(self.session)
        return self.presence

    def close(self) -> None:
        if self.presence is not None:
            self.presence.close()
        if self.owned:
            self.session.close()


class _Named:
    """A Zenoh publisher whose samples carry this session's name."""

    def __init__(self, publisher: zenoh.Publisher, presence: Presence) -> None:
        self.publisher = publisher
        self.attachment = presence.attachment

    def put(self, data: bytes) -> None:
        self.publisher.put(data, attachment=self.attachment)

    def undeclare(self) -> None:
        self.publisher.undeclare()


def open_transport(
    *,
    connect: Sequence[str] = (),
    listen: Sequence[str] = (),
    scout: bool = False,
    wait: Callable[[str], None] | None = None,
    session: zenoh.Session | None = None,
    wait_s: float | None = None,
    **_ros: object,  # domain, namespace, node_name, report: nothing to zenoh-bridge-ros2dds
) -> ZenohBridge:
    """The zenoh-bridge middleware's entry: the host's session, or one opened here."""
    if session is not None:
        return ZenohBridge(session)
    return ZenohBridge(open_session(connect, listen, scout, wait, wait_s), owned=True)
