"""Test peers of the DDS tests: plain `cyclonedds`, with the ROS 2 types declared here by hand
(not grl's generated ones), as a ROS 2 node on Cyclone DDS would have them.

Every participant is made under tests/conftest.py's loopback CYCLONEDDS_URI and deleted
at the end of its test (the `dds_peer` fixture of tests/bridge/conftest.py).
"""

# no `from __future__ import annotations`: cyclonedds reads the struct fields' real types
import random
import time
from collections.abc import Callable
from dataclasses import dataclass

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import (
    array,
    bounded_str,
    float32,
    float64,
    int32,
    sequence,
    uint8,
    uint32,
)
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration


@dataclass
class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: float64
    y: float64
    z: float64


@dataclass
class Twist(IdlStruct, typename="geometry_msgs::msg::dds_::Twist_"):
    linear: Vector3
    angular: Vector3


@dataclass
class Bool(IdlStruct, typename="std_msgs::msg::dds_::Bool_"):
    data: bool


@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32
    nanosec: uint32


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time
    frame_id: str


@dataclass
class LaserScan(IdlStruct, typename="sensor_msgs::msg::dds_::LaserScan_"):
    header: Header
    angle_min: float32
    angle_max: float32
    angle_increment: float32
    time_increment: float32
    scan_time: float32
    range_min: float32
    range_max: float32
    ranges: sequence[float32]
    intensities: sequence[float32]


@dataclass
class Point(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: float64
    y: float64
    z: float64


@dataclass
class Quaternion(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: float64
    y: float64
    z: float64
    w: float64


@dataclass
class Pose(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point
    orientation: Quaternion


@dataclass
class PoseWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::PoseWithCovariance_"):
    pose: Pose
    covariance: array[float64, 36]


@dataclass
class TwistWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::TwistWithCovariance_"):
    twist: Twist
    covariance: array[float64, 36]


@dataclass
class Odometry(IdlStruct, typename="nav_msgs::msg::dds_::Odometry_"):
    header: Header
    child_frame_id: str
    pose: PoseWithCovariance
    twist: TwistWithCovariance


def discovery_types(gid_bytes: int):
    """rmw_dds_common's Gid_, NodeEntitiesInfo_ and ParticipantEntitiesInfo_ with a Gid of
    `gid_bytes` (16 from Iron on, 24 in Humble)."""

    @dataclass
    class Gid(IdlStruct, typename="rmw_dds_common::msg::dds_::Gid_"):
        data: array[uint8, gid_bytes]

    @dataclass
    class NodeEntitiesInfo(IdlStruct, typename="rmw_dds_common::msg::dds_::NodeEntitiesInfo_"):
        node_namespace: bounded_str[256]
        node_name: bounded_str[256]
        reader_gid_seq: sequence[Gid]
        writer_gid_seq: sequence[Gid]

    @dataclass
    class ParticipantEntitiesInfo(
        IdlStruct, typename="rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_"
    ):
        gid: Gid
        node_entities_info_seq: sequence[NodeEntitiesInfo]

    return Gid, NodeEntitiesInfo, ParticipantEntitiesInfo


def ros_qos(reliable: bool = True, depth: int = 10, transient_local: bool = False) -> Qos:
    return Qos(
        Policy.Reliability.Reliable(duration(seconds=1))
        if reliable
        else Policy.Reliability.BestEffort,
        Policy.Durability.TransientLocal if transient_local else Policy.Durability.Volatile,
        Policy.History.KeepLast(depth),
    )


class DdsPeer:
    """One DDS participant of a test, and its readers and writers."""

    def __init__(self, domain: int = 0) -> None:
        self.participant = DomainParticipant(domain)
        self.entities: list = []
        self._topics: dict[str, Topic] = {}

    def topic(self, name: str, struct) -> Topic:
        if name not in self._topics:
            self._topics[name] = Topic(self.participant, name, struct)
        return self._topics[name]

    def writer(self, name: str, struct, qos: Qos | None = None) -> DataWriter:
        w = DataWriter(self.participant, self.topic(name, struct), qos or ros_qos())
        self.entities.append(w)
        return w

    def reader(self, name: str, struct, qos: Qos | None = None) -> DataReader:
        r = DataReader(self.participant, self.topic(name, struct), qos or ros_qos())
        self.entities.append(r)
        return r

    def close(self) -> None:
        for e in [*reversed(self.entities), *self._topics.values(), self.participant]:
            e.__del__()  # cyclonedds deletes an entity when its object goes; now, in order
        self.entities.clear()


def random_domain() -> int:
    """A DDS domain id for one test (1 to 232), so that two test runs on one machine (each on
    loopback) do not hear each other."""
    return random.randint(1, 232)


def wait_for(what: Callable[[], object], seconds: float = 10.0, every: float = 0.02):
    """`what()` once it is true, polled for up to `seconds`; else its last value."""
    end = time.monotonic() + seconds
    while True:
        got = what()
        if got or time.monotonic() >= end:
            return got
        time.sleep(every)


def matched(endpoint) -> int:
    """How many remote endpoints a writer or reader has matched."""
    if isinstance(endpoint, DataWriter):
        return len(endpoint.get_matched_subscriptions())
    return len(endpoint.get_matched_publications())


class Graph:
    """What a ROS 2 tool learns of the graph: each node on ros_discovery_info with the topics
    of its readers and writers (their GIDs looked up in DDS's built-in topics)."""

    def __init__(self, peer: DdsPeer, gid_bytes: int = 16) -> None:
        from cyclonedds.builtin import (
            BuiltinDataReader,
            BuiltinTopicDcpsPublication,
            BuiltinTopicDcpsSubscription,
        )

        _, _, info = discovery_types(gid_bytes)
        self.info = peer.reader(
            "ros_discovery_info", info, ros_qos(depth=100, transient_local=True)
        )
        self.builtin = [
            BuiltinDataReader(peer.participant, BuiltinTopicDcpsPublication),
            BuiltinDataReader(peer.participant, BuiltinTopicDcpsSubscription),
        ]
        peer.entities += self.builtin
        self.participants: dict[bytes, list] = {}
        self.topics: dict[bytes, tuple[str, str]] = {}  # guid -> (topic, type)

    def update(self) -> None:
        for s in self.info.take(N=100):
            self.participants[bytes(s.gid.data[:16])] = s.node_entities_info_seq
        for r in self.builtin:
            for e in r.take(N=100):
                if e.topic_name is not None:
                    self.topics[e.key.bytes] = (e.topic_name, e.type_name)

    def node(self, full_name: str) -> dict | None:
        """{"readers": [(topic, type)], "writers": [...]} of a node `/ns/name`, if known."""
        self.update()
        for nodes in self.participants.values():
            for n in nodes:
                if f"{n.node_namespace.rstrip('/')}/{n.node_name}" == full_name:
                    return {
                        kind: sorted(self.topics.get(bytes(g.data[:16]), ("?", "?")) for g in gids)
                        for kind, gids in (
                            ("readers", n.reader_gid_seq),
                            ("writers", n.writer_gid_seq),
                        )
                    }
        return None
