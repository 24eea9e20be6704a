"""The rmw_zenoh middleware: grl as a ROS 2 node on ROS 2's own Zenoh middleware,
following ros2/rmw_zenoh's design (docs/design.md and rmw_zenoh_cpp/src/detail/).

The wire format is that of rmw_zenoh_cpp since ros2/rmw_zenoh#601 (April 2025: the
attachment without field names): Rolling 0.6.0 on, Kilted, Jazzy 0.2.4 on, Humble
0.1.2 on (WIRE below; docs/bridge.md says what an older Jazzy does).

- Data: a topic is the key `<domain>/<name without the leading />/<DDS type
  name>/<type hash>`, `0/cmd_vel/geometry_msgs::msg::dds_::Twist_/RIHS01_9c45...`, the
  hash REP-2016's RIHS01. A subscription takes any hash of its type name (another
  distribution's, Humble's `TypeHashNotSupported`) and says so once when it differs.
- Every sample carries a 33-byte attachment: the sequence number (int64 LE, from 1),
  the source timestamp (int64 LE, ns since the epoch), the GID's length (one byte, 16)
  and the GID. rmw_zenoh subscribers drop a sample without one; grl reads samples with
  or without one.
- The ROS graph is made of liveliness tokens: the node's
  `@ros2_lv/<domain>/<zid>/<nid>/<nid>/NN/<enclave>/<namespace>/<node>` and one per
  publisher (MP) and subscription (MS), `.../<nid>/<eid>/MP/<enclave>/<namespace>/<node>/
  <topic>/<type>/<hash>/<qos>`, with `/` written `%` in names (the empty namespace and
  the enclave `/` are `%`).
- The GID of an entity is XXH3-128 of its token key, as rmw_zenoh computes it
  (grl/bridge/xxh3.py), so the GID a message carries is the one the graph shows.
- Humble's rmw_zenoh (ROS_DISTRO=humble) has no type hashes, `TypeHashNotSupported` in
  their place, and 24-byte GIDs (the 16 of the hash, then zeros): grl writes those there.
- The session is a Zenoh peer, as rmw_zenoh's nodes open it: it connects to the router
  at tcp/localhost:7447 unless told otherwise, listens on a free loopback port (so the
  peers of one machine reach each other directly, as rmw_zenoh's tcp/localhost:0),
  multicast scouting off.
"""

from __future__ import annotations

import itertools
import json
import struct
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from grl.errors import GrlError

from . import messages
from .dds import distro_for
from .idl import dds_type_name, gid_bytes, gid_store
from .middleware import Qos
from .session import no_robot, zenoh_config, zenoh_message, zenoh_module
from .xxh3 import gid as key_gid

if TYPE_CHECKING:
    import zenoh

WIRE = "rmw_zenoh_cpp with ros2/rmw_zenoh#601: Rolling 0.6.0+, Kilted, Jazzy 0.2.4+, Humble 0.1.2+"
DEFAULT_ENDPOINT = "tcp/localhost:7447"  # rmw_zenoh's router
LISTEN = "tcp/127.0.0.1:0"
ADMIN = "@ros2_lv"
KINDS = ("NN", "MP", "MS", "SS", "SC")
GID_SIZE = 16  # RMW_GID_STORAGE_SIZE from Iron on (Humble's is 24)
NO_HASH = "TypeHashNotSupported"  # Humble's rmw_zenoh, in place of a hash
_ATTACHMENT = struct.Struct("<qqB")  # sequence number, source timestamp, GID length
QOS_DEPTH = 42  # rmw_zenoh's default depth: a token leaves out whatever is its default


def mangle(name: str) -> str:
    """A name as a token writes it: `/robot1/cmd_vel` is `%robot1%cmd_vel`."""
    return name.replace("/", "%")


def demangle(part: str) -> str:
    return part.replace("%", "/")


def type_hash(msgtype: str) -> str:
    """REP-2016's hash of a message type as grl knows it: `RIHS01_<sha256 hex>`."""
    return messages.typestore().hash_rihs01(msgtype)


def data_key(domain: int, topic: str, msgtype: str, hash_: str) -> str:
    """The Zenoh key of a topic's data:
    `0/robot1/cmd_vel/geometry_msgs::msg::dds_::Twist_/RIHS01_9c45...`."""
    return f"{domain}/{topic.strip('/')}/{dds_type_name(msgtype)}/{hash_}"


def qos_string(qos: Qos) -> str:
    """rmw_zenoh's QoS part of a token, `rel:dur:hist,depth:deadline:lifespan:liveliness`,
    a field empty where it is rmw_zenoh's default (RELIABLE, VOLATILE, KEEP_LAST 42,
    infinite durations, AUTOMATIC): ROS's default QoS is `::,10:,:,:,,`."""
    reliability = "" if qos.reliable else "2"  # RMW_QOS_POLICY_RELIABILITY_BEST_EFFORT
    durability = "1" if qos.transient_local else ""  # ..._DURABILITY_TRANSIENT_LOCAL
    depth = "" if qos.depth == QOS_DEPTH else str(qos.depth)
    return f"{reliability}:{durability}:,{depth}:,:,:,,"


def parse_qos(text: str) -> Qos:
    """The Qos of a token's QoS part; ValueError if it is not one. Values grl has no word
    for (KEEP_ALL, a deadline) are taken as they come: only their shape is checked."""
    parts = text.split(":")
    fields = [f for p in parts for f in p.split(",")]
    if [p.count(",") for p in parts] != [0, 0, 1, 1, 1, 2] or not all(
        f.isdigit() or not f for f in fields
    ):
        raise ValueError(f"not an rmw_zenoh QoS: {text!r}")
    depth = parts[2].split(",")[1]
    return Qos(
        reliable=parts[0] != "2",
        transient_local=parts[1] == "1",
        depth=int(depth) if depth else QOS_DEPTH,
    )


@dataclass(frozen=True)
class Entity:
    """One liveliness token of the ROS graph: a node (kind NN) or an endpoint."""

    domain: int
    zid: str
    nid: str
    eid: str
    kind: str  # NN, MP, MS, SS, SC
    enclave: str
    namespace: str  # "/" or "/robot1"
    node: str
    topic: str = ""  # "/robot1/cmd_vel"
    type: str = ""  # "geometry_msgs::msg::dds_::Twist_"
    hash: str = ""
    qos: str = ""

    @property
    def key(self) -> str:
        parts = [ADMIN, str(self.domain), self.zid, self.nid, self.eid, self.kind]
        parts += [mangle(self.enclave), mangle(self.namespace), mangle(self.node)]
        if self.kind != "NN":
            parts += [mangle(self.topic), mangle(self.type), mangle(self.hash), self.qos]
        return "/".join(parts)

    @property
    def node_name(self) -> str:
        """The node's fully qualified name: `/robot1/teleop`."""
        return f"{self.namespace.rstrip('/')}/{self.node}"

    def gid(self, size: int = GID_SIZE) -> bytes:
        """The entity's GID: XXH3-128 of its key, then zeros up to `size` (Humble's 24)."""
        return key_gid(self.key).ljust(size, b"\0")


def parse_token(key: str) -> Entity:
    """The Entity of a liveliness token's key; ValueError if it is not one of rmw_zenoh's."""
    parts = key.split("/")
    if len(parts) not in (9, 13) or parts[0] != ADMIN or "" in parts:
        raise ValueError(f"not an rmw_zenoh liveliness token: {key!r}")
    domain, zid, nid, eid, kind = parts[1:6]
    if not domain.isdigit() or kind not in KINDS or (len(parts) == 9) != (kind == "NN"):
        raise ValueError(f"not an rmw_zenoh liveliness token: {key!r}")
    enclave, namespace, node = (demangle(p) for p in parts[6:9])
    if len(parts) == 9:
        return Entity(int(domain), zid, nid, eid, kind, enclave, namespace, node)
    parse_qos(parts[12])
    topic, type_, hash_ = (demangle(p) for p in parts[9:12])
    return Entity(
        int(domain), zid, nid, eid, kind, enclave, namespace, node, topic, type_, hash_, parts[12]
    )


def attachment(sequence: int, timestamp_ns: int, gid: bytes) -> bytes:
    """What rmw_zenoh attaches to a sample: 33 bytes (41 on Humble, whose GIDs are 24)."""
    return _ATTACHMENT.pack(sequence, timestamp_ns, len(gid)) + gid


def read_attachment(data: bytes) -> tuple[int, int, bytes]:
    """(sequence number, source timestamp ns, GID) of an attachment; ValueError if it is
    not one."""
    size = _ATTACHMENT.size
    if len(data) < size or data[size - 1] not in (16, 24) or len(data) != size + data[size - 1]:
        raise ValueError(f"not an rmw_zenoh attachment ({len(data)} bytes)")
    sequence, timestamp, _ = _ATTACHMENT.unpack_from(data)
    return sequence, timestamp, bytes(data[size:])


class _Endpoint:
    """A publisher or subscription: its Zenoh side and its token, undeclared together."""

    def __init__(self, owner: RmwZenoh, entity: Entity, zenoh_side: Any, token: Any):
        # zenoh_side: a zenoh Publisher or Subscriber, or zenoh-ext's advanced one
        self.owner, self.entity, self._zenoh, self._token = owner, entity, zenoh_side, token

    def undeclare(self) -> None:
        self.owner._forget(self.entity)
        for part in (self._token, self._zenoh):
            try:
                part.undeclare()
            except Exception:  # closing: nothing left to tell
                pass


class _Publisher(_Endpoint):
    """A publisher: each sample with the attachment rmw_zenoh's subscriptions need."""

    def __init__(self, owner: RmwZenoh, entity: Entity, publisher: Any, token: Any):
        super().__init__(owner, entity, publisher, token)
        self._gid = entity.gid(owner.gid_size)
        self._sequence = itertools.count(1)
        self._lock = threading.Lock()

    def put(self, data: bytes) -> None:
        with self._lock:  # the sequence numbers in the order the samples go out
            extra = attachment(next(self._sequence), time.time_ns(), self._gid)
            self._zenoh.put(data, attachment=extra)


class RmwZenoh:
    """The rmw_zenoh transport (grl.bridge.middleware.Transport): a node `node_name` in
    `namespace` on a Zenoh session, which it closes only if `owned`."""

    name = "rmw_zenoh"

    def __init__(
        self,
        session: zenoh.Session,
        owned: bool = False,
        domain: int = 0,
        namespace: str = "",
        node_name: str = "grl",
        report: Callable[[str], None] | None = None,
        enclave: str = "/",
        distro: str = "jazzy",
    ) -> None:
        self.zenoh = zenoh_module()
        self.session = session
        self.owned = owned
        self.domain = domain
        self.humble = gid_store(distro) == "humble"  # before Iron: no type hashes
        self.gid_size = gid_bytes(distro)  # RMW_GID_STORAGE_SIZE: 24 before Iron, then 16
        self.report = report or (lambda text: None)
        self.zid = str(session.info.zid())
        self._ids = itertools.count()  # one per node and endpoint, as rmw_zenoh's context
        nid = str(next(self._ids))
        ns = "/" + namespace.strip("/")
        self.node = Entity(domain, self.zid, nid, nid, "NN", enclave, ns, node_name)
        self.graph: dict[str, Entity] = {}  # token key -> entity, everyone's
        self.own: set[str] = set()  # the keys of this transport's tokens
        self.malformed_tokens = 0
        self.without_attachment = 0  # samples that came without one (read all the same)
        self.bad_attachment = 0  # samples with one that is not rmw_zenoh's (read all the same)
        self.failed = 0  # samples whose delivery raised (the callback's own bug)
        self._hashes_told: set[tuple[str, str]] = set()
        self._lock = threading.Lock()
        self._graph_sub = session.liveliness().declare_subscriber(
            f"{ADMIN}/{domain}/**", self._token, history=True
        )
        self._node_token = self._declare_token(self.node)

    # --- the graph ---------------------------------------------------------------------

    def _declare_token(self, entity: Entity) -> zenoh.LivelinessToken:
        with self._lock:
            self.own.add(entity.key)
        return self.session.liveliness().declare_token(entity.key)

    def _forget(self, entity: Entity) -> None:
        with self._lock:
            self.own.discard(entity.key)

    def _token(self, sample: zenoh.Sample) -> None:
        """A token appearing or going (in Zenoh's thread): the graph, or a count."""
        key = str(sample.key_expr)
        try:
            entity = parse_token(key)
        except ValueError:
            self.malformed_tokens += 1
            return
        with self._lock:
            if sample.kind == self.zenoh.SampleKind.DELETE:
                self.graph.pop(key, None)
            else:
                self.graph[key] = entity

    def publishers_of(self, topic: str) -> list[str]:
        """The other publishers (MP tokens) of `topic`: their nodes and Zenoh sessions,
        `/teleop (zenoh session 5a4aac69)`, one each (two nodes may share a name)."""
        with self._lock:
            return sorted(
                f"{e.node_name} (zenoh session {e.zid[:8]})"
                for k, e in self.graph.items()
                if e.kind == "MP" and e.topic == topic and k not in self.own
            )

    # --- endpoints ---------------------------------------------------------------------

    def _entity(self, kind: str, topic: str, msgtype: str, qos: Qos) -> Entity:
        n = self.node
        return Entity(
            self.domain,
            self.zid,
            n.nid,
            str(next(self._ids)),
            kind,
            n.enclave,
            n.namespace,
            n.node,
            topic,
            dds_type_name(msgtype),
            NO_HASH if self.humble else type_hash(msgtype),
            qos_string(qos),
        )

    def publisher(self, topic: str, msgtype: str, qos: Qos) -> _Publisher:
        z = self.zenoh
        entity = self._entity("MP", topic, msgtype, qos)
        key = data_key(self.domain, topic, msgtype, entity.hash)
        options = {
            "congestion_control": z.CongestionControl.DROP,
            "reliability": z.Reliability.RELIABLE if qos.reliable else z.Reliability.BEST_EFFORT,
        }
        if qos.transient_local:  # late joiners get the last `depth` samples, as rmw_zenoh
            import zenoh.ext as zext

            publisher: Any = zext.declare_advanced_publisher(
                self.session,
                key,
                cache=zext.CacheConfig(max_samples=qos.depth),
                publisher_detection=True,
                **options,
            )
        else:
            publisher = self.session.declare_publisher(key, **options)
        return _Publisher(self, entity, publisher, self._declare_token(entity))

    def subscriber(
        self, topic: str, msgtype: str, qos: Qos, callback: Callable[[bytes], None]
    ) -> _Endpoint:
        entity = self._entity("MS", topic, msgtype, qos)
        ours = entity.hash

        def got(sample: zenoh.Sample) -> None:
            try:
                extra = sample.attachment
                if extra is None:
                    self.without_attachment += 1
                else:
                    try:
                        read_attachment(extra.to_bytes())
                    except ValueError:
                        self.bad_attachment += 1
                theirs = str(sample.key_expr).rpartition("/")[2]
                if theirs != ours and (topic, theirs) not in self._hashes_told:
                    self._hashes_told.add((topic, theirs))
                    self.report(
                        f"{topic.lstrip('/')}: the publisher's type hash {theirs} is not "
                        f"grl's {ours} (another ROS 2 distribution?): read as {msgtype}"
                    )
                callback(bytes(sample.payload.to_bytes()))
            except Exception:  # nothing may raise into Zenoh's thread
                self.failed += 1

        key = data_key(self.domain, topic, msgtype, "*")  # any distribution's hash
        if qos.transient_local:
            import zenoh.ext as zext

            subscriber: Any = zext.declare_advanced_subscriber(
                self.session,
                key,
                got,
                history=zext.HistoryConfig(detect_late_publishers=True, max_samples=qos.depth),
                subscriber_detection=True,
            )
        else:
            subscriber = self.session.declare_subscriber(key, got)
        return _Endpoint(self, entity, subscriber, self._declare_token(entity))

    def close(self) -> None:
        for part in (self._node_token, self._graph_sub):
            try:
                part.undeclare()
            except Exception:  # closing: nothing left to tell
                pass
        if self.owned:
            self.session.close()


def open_session(
    connect: Sequence[str],
    listen: Sequence[str],
    scout: bool = False,
    wait: Callable[[str], None] | None = None,
    wait_s: float | None = None,
) -> zenoh.Session:
    """A Zenoh peer as rmw_zenoh's nodes open one. A peer opens whether or not its router
    is up (and reaches it when it comes); with `wait` this returns only once it has reached
    a router or peer (told once while it has not), waiting at most `wait_s` if given."""
    zenoh = zenoh_module()
    more = {"timestamping/enabled": "true"}  # as rmw_zenoh: its transient-local cache
    if not listen:  # port 0, a free one: no endpoint the user may give (check_endpoint)
        more["listen/endpoints"] = json.dumps([LISTEN])
    config = zenoh_config("peer", connect, listen, scout, **more)
    try:
        session = zenoh.open(config)
    except zenoh.ZError as e:
        raise GrlError(f"cannot open the Zenoh session: {zenoh_message(e)}") from None
    if wait is not None and connect:
        end = None if wait_s is None else time.monotonic() + wait_s
        told = False
        while not (list(session.info.routers_zid()) or list(session.info.peers_zid())):
            if end is not None and time.monotonic() >= end:
                session.close()
                raise no_robot(connect)
            if not told:
                bound = "" if wait_s is None else f", up to {wait_s:g} s"
                wait(
                    f"waiting for {' '.join(connect)} (is the Zenoh router up? "
                    f"ros2 run rmw_zenoh_cpp rmw_zenohd{bound})"
                )
                told = True
            time.sleep(0.1)
    return session


def open_transport(
    *,
    connect: Sequence[str] = (),
    listen: Sequence[str] = (),
    scout: bool = False,
    wait: Callable[[str], None] | None = None,
    wait_s: float | None = None,
    session: zenoh.Session | None = None,
    domain: int = 0,
    namespace: str = "",
    node_name: str = "grl",
    report: Callable[[str], None] | None = None,
    distro: str | None = None,
    **_other: object,
) -> RmwZenoh:
    """The rmw_zenoh middleware's entry: a node on the host's session, or on one opened
    here (connected to tcp/localhost:7447 when no endpoint is given). `distro` (else
    ROS_DISTRO, else jazzy) says whether it is Humble's rmw_zenoh."""
    distro = distro_for(distro)
    if session is not None:
        return RmwZenoh(session, False, domain, namespace, node_name, report, distro=distro)
    if not connect and not listen:
        connect = [DEFAULT_ENDPOINT]
    opened = open_session(connect, listen, scout, wait, wait_s)
    try:
        return RmwZenoh(opened, True, domain, namespace, node_name, report, distro=distro)
    except BaseException:
        opened.close()
        raise
