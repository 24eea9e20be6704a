"""Zenoh sessions and key expressions, as zenoh-bridge-ros2dds names ROS 2 topics.

A topic `/cmd_vel` is the key `cmd_vel`; under a namespace `robot1` it is
`robot1/cmd_vel`, so several robots share one network. A session is a Zenoh peer
that connects to or listens on the endpoints it is given and nothing else: multicast
scouting is off unless asked for, and with no `listen` endpoint it opens no port.

`zenoh` is imported only here, and only when a session is opened, so the rest of
grl runs without the `ros` extra.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence

from grl.errors import GrlError

DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"
EXTRA = "the ROS 2 bridge needs the ros extra: pip install 'grl[ros]'"

_ENDPOINT = re.compile(r"^(tcp|udp|tls|quic|ws)/(\[[0-9A-Fa-f:.]+\]|[^/\[\]:?#]+):(\d{1,5})"
                       r"([?#].*)?$|^(unixsock-stream|serial)/[^?#]+([?#].*)?$")
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*$")


def zenoh_module():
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
        raise GrlError(f"{text!r} is not a Zenoh endpoint: write PROTOCOL/HOST:PORT, "
                       f"for example {DEFAULT_ENDPOINT}")
    return text


def check_topic(name: str) -> str:
    """A ROS 2 topic name without its leading slash, or an error saying why not."""
    bare = name[1:] if name.startswith("/") else name
    if not _NAME.match(bare):
        raise GrlError(f"{name!r} is not a ROS 2 topic name (letters, digits and _ "
                       "in parts separated by /)")
    return bare


def topic_key(topic: str, namespace: str = "") -> str:
    """The Zenoh key of a topic under a namespace: `robot1/cmd_vel`."""
    ns = namespace.strip("/")
    if ns:
        check_topic(ns)
    key = check_topic(topic)
    return f"{ns}/{key}" if ns else key


def open_session(connect: Sequence[str] = (), listen: Sequence[str] = (),
                 scout: bool = False):
    """A Zenoh peer session on exactly these endpoints (multicast scouting only if
    `scout`). Connecting keeps retrying in the background until the other side is up."""
    zenoh = zenoh_module()
    for e in [*connect, *listen]:
        check_endpoint(e)
    config = zenoh.Config()
    try:
        config.insert_json5("mode", '"peer"')
        config.insert_json5("connect/endpoints", json.dumps(list(connect)))
        config.insert_json5("listen/endpoints", json.dumps(list(listen)))
        config.insert_json5("scouting/multicast/enabled", "true" if scout else "false")
        return zenoh.open(config)
    except zenoh.ZError as e:
        raise GrlError(f"cannot open the Zenoh session: {zenoh_message(e)}") from None


def zenoh_message(e: Exception) -> str:
    """A Zenoh error without the Rust source locations it carries."""
    text = re.sub(r" at /\S+\.rs:\d+\.?", "", str(e))
    m = re.search(r'msg: "(.*?)"', text)  # a configuration error wraps the sentence
    return (m.group(1) if m else text).strip()
