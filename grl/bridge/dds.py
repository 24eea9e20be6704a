"""The dds middleware: grl as a ROS 2 node on DDS itself, through Cyclone DDS (`cyclonedds`).

This is what ROS 2's DDS rmw implementations put on the wire, so a ROS 2 robot on
Humble, Jazzy or later (rmw_cyclonedds_cpp, or rmw_fastrtps_cpp: both speak DDS) sees
grl as one of its nodes and needs no bridge:

- a topic `/robot1/cmd_vel` is the DDS topic `rt/robot1/cmd_vel`, of the DDS type
  `geometry_msgs::msg::dds_::Twist_` (grl/bridge/idl.py generates the types);
- the payload is the message's CDR with its 4-byte encapsulation header, exactly what
  grl/bridge/messages.py encodes, passed through untouched (padded to 4 bytes as DDS
  does, the padding counted in the header's options);
- QoS as the caller asks (grl.bridge.middleware.Qos: RELIABLE or BEST_EFFORT, VOLATILE or
  TRANSIENT_LOCAL, KEEP_LAST depth), set as rmw_cyclonedds_cpp sets it;
- the node: one DDS participant (USER_DATA `enclave=/;`) that publishes its node's name,
  namespace and the GIDs of its readers and writers on `ros_discovery_info`
  (rmw_dds_common/msg/ParticipantEntitiesInfo, reliable, transient-local, keep last 1),
  so `ros2 node list` shows `/grl` and `ros2 topic info -v` names it. A GID is the
  entity's 16-byte DDS GUID; Humble's Gid message holds 24 bytes, later ones 16, so the
  distribution (ROS_DISTRO) picks the message (default jazzy, the layout of every
  distribution since Iron).

Where it finds its peers is Cyclone DDS's configuration, `CYCLONEDDS_URI`, as for every
ROS 2 node on Cyclone (multicast discovery on every interface unless it says otherwise);
the domain is the ROS domain id.

Nothing received runs in Cyclone's receive threads: one thread of the transport waits on
the readers and hands each message's bytes to its subscriber's callback, whose exceptions
are counted, never raised into DDS.
"""

from __future__ import annotations

import os
import sys
import threading
import time
import uuid
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from grl.errors import GrlError

from . import idl, messages
from .middleware import Qos, check_node_name
from .session import check_topic

ROS_TOPIC_PREFIX = "rt"
DISCOVERY_TOPIC = "ros_discovery_info"
DISCOVERY_TYPE = "rmw_dds_common/msg/ParticipantEntitiesInfo"
DEFAULT_DISTRO = "jazzy"
GUID_BYTES = 16
_TAKE = 64  # samples taken from a reader at a time
NAMING = 0.25  # seconds a writer no node claims yet waits for its node's name


def dds_topic(topic: str) -> str:
    """The DDS topic of a fully qualified ROS topic name: `/robot1/cmd_vel` is
    `rt/robot1/cmd_vel`."""
    return f"{ROS_TOPIC_PREFIX}/{check_topic(topic)}"


def node_namespace(namespace: str) -> str:
    """A node's namespace as ROS writes it: `/` for none, else `/robot1`."""
    bare = namespace.strip("/")
    return "/" + check_topic(bare) if bare else "/"


def distro_for(arg: str | None, environ: Mapping[str, str] = os.environ) -> str:
    """The ROS 2 distribution whose discovery message grl speaks: `arg`, else ROS_DISTRO,
    else jazzy."""
    return (arg or environ.get("ROS_DISTRO", "").strip() or DEFAULT_DISTRO).lower()


def _join(ddsdomain: Any, core: Any, qos: Any, domain: int) -> Any:
    """grl's participant on DDS domain `domain` (ROS 2's enclave in its user data)."""
    try:
        return ddsdomain.DomainParticipant(domain, qos=qos.Qos(qos.Policy.Userdata(b"enclave=/;")))
    except core.DDSException as e:  # a bad CYCLONEDDS_URI, no such interface, ...
        raise GrlError(
            f"cannot join DDS domain {domain}: Cyclone DDS refused (code {e.code}; "
            "is CYCLONEDDS_URI right? Cyclone DDS says why just above)"
        ) from None


def _delete(entity: Any) -> None:
    """Delete a cyclonedds entity now (cyclonedds deletes one when its object is collected;
    its __del__ is that deletion, safe to call twice)."""
    try:
        entity.__del__()
    except Exception:  # closing: nothing left to tell
        pass


def _gid(guid: Any, gid_class: Any, length: int) -> Any:
    return gid_class(data=list(guid.bytes.ljust(length, b"\0")))


class DdsPublisher:
    """One DDS writer of a topic. `put(data)` writes the CDR bytes as they are."""

    def __init__(self, transport: Dds, topic: str, writer: Any) -> None:
        self.transport = transport
        self.topic = topic
        self.writer = writer
        self.failed = 0  # writes DDS refused (reported once)

    def put(self, data: bytes) -> None:
        pad = -len(data) % 4
        if pad:  # DDS carries whole 4-byte words; the header's options count the padding
            data = data[:3] + bytes([data[3] | pad]) + data[4:] + b"\0" * pad
        ret = self.transport._write(self.writer, data)
        if ret < 0:
            self.failed += 1
            if self.failed == 1:
                self.transport.report(
                    f"{self.topic}: DDS did not take a message (code {ret}); "
                    "further ones are counted"
                )

    def undeclare(self) -> None:
        self.transport._forget(self)


class DdsSubscriber:
    """One DDS reader of a topic, its messages' bytes handed to `callback`."""

    def __init__(
        self, transport: Dds, topic: str, reader: Any, callback: Callable[[bytes], None]
    ) -> None:
        self.transport = transport
        self.topic = topic
        self.reader = reader
        self.callback = callback
        self.condition: Any = None
        self.failed = 0  # messages whose callback raised

    def drain(self) -> None:
        """Hand every message waiting in the reader to the callback (the transport's thread)."""
        while True:
            got = self.transport._take(self.reader)
            if not isinstance(got, list) or not got:
                return
            for data, info in got:
                if not info.valid_data:  # a writer went away: no message
                    continue
                try:
                    self.callback(bytes(data))
                except Exception:  # nothing may raise into DDS
                    self.failed += 1

    def undeclare(self) -> None:
        self.transport._forget(self)


class Dds:
    """grl's node on a DDS domain: the Transport of the `dds` middleware."""

    name = "dds"

    def __init__(
        self,
        domain: int = 0,
        namespace: str = "",
        node_name: str = "grl",
        distro: str = DEFAULT_DISTRO,
        report: Callable[[str], None] | None = None,
    ) -> None:
        idl.cyclonedds_module()  # or the error saying how to install it
        from cyclonedds import core, pub, qos, sub, topic, util
        from cyclonedds import domain as ddsdomain
        from cyclonedds._clayer import ddspy_take, ddspy_write
        from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication

        self._core, self._pub, self._sub, self._topic_mod = core, pub, sub, topic
        self._policy, self._qos_class, self._duration = qos.Policy, qos.Qos, util.duration
        self._ddspy_take, self._ddspy_write = ddspy_take, ddspy_write
        self._any = core.SampleState.Any | core.ViewState.Any | core.InstanceState.Any
        self.report = report or (lambda text: print(text, file=sys.stderr, flush=True))
        self.domain = domain
        self.node_name = check_node_name(node_name)
        self.namespace = node_namespace(namespace)
        self.distro = distro
        gids = idl.gid_store(distro)
        self._gid_class = idl.struct("rmw_dds_common/msg/Gid", gids)
        self._gid_length = idl.gid_bytes(distro)
        self._info_class = idl.struct(DISCOVERY_TYPE, gids)
        self._node_class = idl.struct("rmw_dds_common/msg/NodeEntitiesInfo", gids)
        self._lock = threading.RLock()
        self._topics: dict[str, Any] = {}
        self._publishers: list[DdsPublisher] = []
        self._subscribers: list[DdsSubscriber] = []
        # every writer discovery shows: guid -> (topic, participant, when first seen)
        self._writers: dict[bytes, tuple[str, bytes, float]] = {}
        self._nodes: dict[bytes, list[tuple[str, str, set, set]]] = {}  # others' nodes
        self.discovery_malformed = 0
        self.broken: str | None = None  # why the transport's thread stopped, if it did
        self._closed = False
        self.participant = _join(ddsdomain, core, qos, domain)
        try:
            self._discover(BuiltinDataReader, BuiltinTopicDcpsPublication)
            self._announce()
        except BaseException:
            _delete(self.participant)
            raise
        self._thread = threading.Thread(target=self._dispatch, name="grl dds", daemon=True)
        self._thread.start()

    def _discover(self, builtin_reader: Any, publication: Any) -> None:
        """The readers of discovery: others' nodes (ros_discovery_info, announced on
        it too) and their writers (the DCPSPublication built-in topic), in one waitset."""
        core, pub, sub = self._core, self._pub, self._sub
        discovery = self._make_topic(DISCOVERY_TOPIC, self._info_class)
        dq = Qos(reliable=True, transient_local=True, depth=1)
        self._announcer = pub.DataWriter(self.participant, discovery, self._dds_qos(dq))
        self._discovery = sub.DataReader(
            self.participant,
            discovery,
            self._dds_qos(Qos(reliable=True, transient_local=True, depth=100), local=False),
        )
        self._publications = builtin_reader(self.participant, publication)
        self._waitset = core.WaitSet(self.participant)
        self._conditions = [
            core.ReadCondition(r, self._any) for r in (self._discovery, self._publications)
        ]
        for c in self._conditions:
            self._waitset.attach(c)

    # --- the Transport -------------------------------------------------------------------

    def publisher(self, topic: str, msgtype: str, qos: Qos) -> DdsPublisher:
        with self._lock:
            self._check_open()
            t = self._make_topic(dds_topic(topic), idl.struct(msgtype))
            writer = self._pub.DataWriter(self.participant, t, self._dds_qos(qos, msgtype))
            p = DdsPublisher(self, topic, writer)
            self._publishers.append(p)
            self._announce()
            return p

    def subscriber(
        self, topic: str, msgtype: str, qos: Qos, callback: Callable[[bytes], None]
    ) -> DdsSubscriber:
        with self._lock:
            self._check_open()
            t = self._make_topic(dds_topic(topic), idl.struct(msgtype))
            reader = self._sub.DataReader(self.participant, t, self._dds_qos(qos, msgtype))
            s = DdsSubscriber(self, topic, reader, callback)
            s.condition = self._core.ReadCondition(reader, self._any)
            self._subscribers.append(s)
            self._waitset.attach(s.condition)
            self._announce()
            return s

    def publishers_of(self, topic: str) -> list[str]:
        """Other participants' DDS writers of `topic`, by the node that owns each (as
        `/namespace/name`, or `a DDS writer of participant GUID` for a writer no node
        claims): every writer DDS discovery reports, whatever its QoS. A writer no node
        claims yet is held back for NAMING seconds after it was discovered, the time its
        node's ros_discovery_info takes to follow, so that it is told by its name."""
        if self.broken is not None:  # no discovery any more: another commander goes unseen
            raise GrlError(f"the DDS transport stopped receiving ({self.broken})")
        name = dds_topic(topic)
        mine = self.participant.guid.bytes
        now = time.monotonic()
        out = set()
        with self._lock:
            for guid, (t, ppant, seen) in self._writers.items():
                if t == name and ppant != mine:
                    owner = self._owner(guid, ppant)
                    if owner is not None or now - seen >= NAMING:
                        out.add(owner or f"a DDS writer of participant {uuid.UUID(bytes=ppant)}")
        return sorted(out)

    def nodes(self) -> list[str]:
        """The other ROS 2 nodes this node has heard of on ros_discovery_info."""
        with self._lock:
            return sorted(
                _full_name(ns, n) for infos in self._nodes.values() for ns, n, _, _ in infos
            )

    def close(self) -> None:
        with self._lock:
            if self._closed:
                return
            self._closed = True
            self._waitset.set_trigger(True)
        self._thread.join(timeout=5.0)
        with self._lock:
            for s in self._subscribers:
                self._delete_endpoint(s)
            for p in self._publishers:
                self._delete_endpoint(p)
            self._subscribers.clear()
            self._publishers.clear()
            for e in [*self._conditions, self._waitset, self._publications, self._discovery]:
                _delete(e)
            _delete(self._announcer)
            for t in self._topics.values():
                _delete(t)
            _delete(self.participant)

    # --- inside ---------------------------------------------------------------------------

    def _check_open(self) -> None:
        if self._closed:
            raise GrlError("the DDS transport is closed")

    def _make_topic(self, name: str, struct: Any) -> Any:
        t = self._topics.get(name)
        if t is None:
            t = self._topics[name] = self._topic_mod.Topic(self.participant, name, struct)
        elif t.data_type is not struct:
            raise GrlError(
                f"the DDS topic {name} carries {t.data_type.__idl_typename__} here, "
                f"so it cannot carry {struct.__idl_typename__}: one topic, one type"
            )
        return t

    def _dds_qos(self, q: Qos, msgtype: str | None = None, local: bool = True) -> Any:
        """A DDS QoS as rmw_cyclonedds_cpp makes it from a ROS 2 one."""
        P = self._policy
        history = P.History.KeepLast(q.depth)
        policies = [
            history,
            P.Reliability.Reliable(max_blocking_time=self._duration(milliseconds=100))
            if q.reliable
            else P.Reliability.BestEffort,
            P.WriterDataLifecycle(autodispose=False),
        ]
        if q.transient_local:
            policies += [
                P.Durability.TransientLocal,
                P.DurabilityService(0, history, -1, -1, -1),
            ]
        else:
            policies.append(P.Durability.Volatile)
        if not local:
            policies.append(P.IgnoreLocal.Participant)
        if msgtype is not None and idl.gid_store(self.distro) != "humble":
            try:  # from Iron on, an endpoint's type hash travels in its USER_DATA
                hash_ = messages.typestore().hash_rihs01(msgtype)
                policies.append(P.Userdata(f"typehash={hash_};".encode()))
            except Exception:  # optional: ROS shows an unknown hash
                pass
        return self._qos_class(*policies)

    def _write(self, writer: Any, data: bytes) -> int:
        return self._ddspy_write(writer._ref, data)

    def _take(self, reader: Any) -> object:
        return self._ddspy_take(reader._ref, self._any, _TAKE)

    def _forget(self, endpoint: DdsPublisher | DdsSubscriber) -> None:
        with self._lock:
            if self._closed:
                return
            group: list = (
                self._subscribers if isinstance(endpoint, DdsSubscriber) else self._publishers
            )
            if endpoint in group:
                group.remove(endpoint)
                self._delete_endpoint(endpoint)
                self._announce()

    def _delete_endpoint(self, endpoint: DdsPublisher | DdsSubscriber) -> None:
        if isinstance(endpoint, DdsSubscriber):
            try:
                self._waitset.detach(endpoint.condition)
            except Exception:  # already detached
                pass
            _delete(endpoint.condition)
            _delete(endpoint.reader)
        else:
            _delete(endpoint.writer)

    def _announce(self) -> None:
        """Publish this node and its endpoints on ros_discovery_info, as rmw does after
        each change (the transient-local writer keeps the last for late joiners)."""
        gid, n = self._gid_class, self._gid_length
        node = self._node_class(
            node_namespace=self.namespace,
            node_name=self.node_name,
            reader_gid_seq=[_gid(s.reader.guid, gid, n) for s in self._subscribers],
            writer_gid_seq=[_gid(p.writer.guid, gid, n) for p in self._publishers],
        )
        info = self._info_class(
            gid=_gid(self.participant.guid, gid, n), node_entities_info_seq=[node]
        )
        self._announcer.write(info)

    def _dispatch(self) -> None:
        """The transport's thread. If it fails it says so, and every later publishers_of
        raises: a bridge then stops with the zero command rather than drive blind."""
        try:
            self._receive()
        except Exception as e:
            self.broken = f"{type(e).__name__}: {e}"
            self.report(
                f"the DDS transport stopped receiving ({self.broken}): no message and no "
                "other commander is heard any more"
            )

    def _receive(self) -> None:
        """Wait for messages and discovery, hand them on."""
        forever = self._duration(seconds=1)
        while True:
            try:
                self._waitset.wait(forever)
            except Exception:  # deleted under us: closing
                return
            with self._lock:
                if self._closed:
                    return
                self._learn()
                subscribers = list(self._subscribers)
            # the callbacks run outside the lock, so that one may call back into the
            # transport (publishers_of); a reader undeclared meanwhile takes nothing
            for s in subscribers:
                s.drain()

    def _learn(self) -> None:
        """Take what discovery brought: others' writers and others' nodes."""
        while True:
            got = self._publications.take(N=_TAKE)
            if not got:
                break
            for w in got:
                key = w.key.bytes
                if w.sample_info.instance_state != self._core.InstanceState.Alive:
                    self._writers.pop(key, None)
                elif w.topic_name is not None:
                    seen = self._writers.get(key, ("", b"", time.monotonic()))[2]
                    self._writers[key] = (w.topic_name, w.participant_key.bytes, seen)
        while True:
            got = self._take(self._discovery)
            if not isinstance(got, list) or not got:
                break
            for data, info in got:
                if not info.valid_data:
                    continue
                try:
                    m = self._info_class.deserialize(bytes(data))
                    self._nodes[bytes(m.gid.data[:GUID_BYTES])] = [
                        (
                            x.node_namespace,
                            x.node_name,
                            {bytes(g.data[:GUID_BYTES]) for g in x.reader_gid_seq},
                            {bytes(g.data[:GUID_BYTES]) for g in x.writer_gid_seq},
                        )
                        for x in m.node_entities_info_seq
                    ]
                except Exception:  # another distribution's layout, or junk
                    self.discovery_malformed += 1

    def _owner(self, guid: bytes, ppant: bytes) -> str | None:
        """The node (`/ns/name`) whose ros_discovery_info claims the writer, if one does."""
        for ns, name, _, writers in self._nodes.get(ppant, []):
            if guid in writers:
                return _full_name(ns, name)
        return None


def _full_name(namespace: str, name: str) -> str:
    return f"{namespace.rstrip('/')}/{name}"


def open_transport(
    *,
    connect: Sequence[str] = (),
    listen: Sequence[str] = (),
    domain: int = 0,
    namespace: str = "",
    node_name: str = "grl",
    report: Callable[[str], None] | None = None,
    distro: str | None = None,
    environ: Mapping[str, str] = os.environ,
    **_zenoh: object,  # scout, wait, session: nothing to DDS, which discovers its peers
) -> Dds:
    """The dds middleware's entry (grl.bridge.middleware)."""
    if connect or listen:
        raise GrlError(
            "--connect and --listen are Zenoh endpoints; DDS finds its peers by discovery "
            "(set CYCLONEDDS_URI to name unicast peers)"
        )
    return Dds(domain, namespace, node_name or "grl", distro_for(distro, environ), report)
