"""grl/bridge/idl.py: the DDS types generated from rosbags' message definitions.

The CDR of each generated struct is byte for byte rosbags' (messages.encode), for messages
filled with varied values (strings of several lengths, sequences of 0 to 3 items, every
number type), for every type a bundled profile names and every type of the typestores.
"""

from __future__ import annotations

import random

import numpy as np
import pytest

from grl.bridge import idl, messages
from grl.bridge.messages import _ARRAY, _BASE, _NAME, DTYPES
from grl.bridge.profile import bundled, load_profile

pytest.importorskip("cyclonedds")  # the ros extra; the test extra installs it


def profile_types() -> list[str]:
    out = set()
    for name in bundled():
        p = load_profile(name)
        out |= {m.msgtype for m in [*p.inputs.values(), *p.outputs.values()]}
    return sorted(out)


def fill(msgtype: str, ts, rng: random.Random):
    """A message of `msgtype` (rosbags' class) with random values in every field."""
    cls = ts.types[msgtype]
    return cls(**{name: _value(desc, ts, rng) for name, desc in ts.fielddefs[msgtype][1]})


def _scalar(base: str, bound: int, rng: random.Random):
    if base == "string":
        n = rng.randint(0, min(bound or 9, 9))
        return "".join(rng.choice("abcxyz_/ 09") for _ in range(n))
    if base == "bool":
        return rng.random() < 0.5
    if base == "byte":  # an octet; rosbags packs it as a signed byte, so 0 to 127 for both
        return rng.randint(0, 127)
    dtype = np.dtype(DTYPES[base])
    if dtype.kind == "f":
        return float(dtype.type(rng.uniform(-1e6, 1e6)))
    info = np.iinfo(dtype)
    return rng.randint(int(info.min), int(info.max))


def _value(desc, ts, rng):
    kind, rest = desc
    if kind == _BASE:
        return _scalar(rest[0], rest[1], rng)
    if kind == _NAME:
        return fill(rest, ts, rng)
    inner, size = rest
    n = size if kind == _ARRAY else rng.randint(0, min(size or 3, 3))
    items = [_value(inner, ts, rng) for _ in range(n)]
    if inner[0] == _BASE and inner[1][0] in DTYPES:
        return np.array(items, dtype=DTYPES[inner[1][0]])
    return items


def to_idl(message, msgtype: str, distro: str, ts):
    """The same message as an object of the generated IDL struct."""
    fields = {}
    for name, desc in ts.fielddefs[msgtype][1]:
        fields[name] = _to_idl(getattr(message, name), desc, distro, ts)
    return idl.struct(msgtype, distro)(**fields)


def _to_idl(value, desc, distro, ts):
    kind, rest = desc
    if kind == _BASE:
        return value
    if kind == _NAME:
        return to_idl(value, rest, distro, ts)
    inner = rest[0]
    return [_to_idl(v, inner, distro, ts) for v in (list(value))] if len(value) else []


def plain(value, desc, ts):
    """A message (rosbags' or the IDL struct's) as nested Python lists and numbers."""
    kind, rest = desc
    if kind == _BASE:
        return (
            value
            if isinstance(value, (str, bool))
            else value.item()
            if hasattr(value, "item")
            else value
        )
    if kind == _NAME:
        return {n: plain(getattr(value, n), d, ts) for n, d in ts.fielddefs[rest][1]}
    return [plain(v, rest[0], ts) for v in value]


def check(msgtype: str, distro: str, seed: int) -> None:
    ts = idl.store(distro)
    rng = random.Random(seed)
    for _ in range(5):
        message = fill(msgtype, ts, rng)
        cdr = bytes(ts.serialize_cdr(message, msgtype, little_endian=True))
        ours = to_idl(message, msgtype, distro, ts).serialize()
        assert ours == cdr, msgtype
        back = idl.struct(msgtype, distro).deserialize(cdr)
        desc = (_NAME, msgtype)
        assert plain(back, desc, ts) == plain(message, desc, ts), msgtype


def test_the_bundled_profiles_name_types():
    assert "geometry_msgs/msg/Twist" in profile_types()


@pytest.mark.parametrize("msgtype", profile_types())
def test_a_profile_types_cdr_is_rosbags_cdr(msgtype):
    check(msgtype, "", seed=1)


def test_grl_robot_and_the_discovery_types_are_rosbags_cdr():
    for msgtype in ("nav_msgs/msg/Odometry", "sensor_msgs/msg/LaserScan", "std_msgs/msg/Bool"):
        check(msgtype, "", seed=2)
    for distro in ("humble", "jazzy", "kilted"):
        check("rmw_dds_common/msg/ParticipantEntitiesInfo", distro, seed=3)


@pytest.mark.parametrize("distro", ["", "jazzy", "kilted"])
def test_every_type_of_a_typestore_is_rosbags_cdr(distro):
    for i, msgtype in enumerate(sorted(idl.store(distro).fielddefs)):
        check(msgtype, distro, seed=i)


def test_type_names_are_ros_2_s():
    twist = idl.struct("geometry_msgs/msg/Twist")
    assert twist.__idl_typename__ == "geometry_msgs::msg::dds_::Twist_"
    linear = twist.__annotations__["linear"]
    assert linear.__idl_typename__ == "geometry_msgs::msg::dds_::Vector3_"
    stamp = idl.struct("std_msgs/msg/Header").__annotations__["stamp"]
    assert stamp.__idl_typename__ == "builtin_interfaces::msg::dds_::Time_"
    assert idl.dds_type_name("sensor_msgs/msg/LaserScan") == "sensor_msgs::msg::dds_::LaserScan_"


def test_the_gid_has_the_length_of_the_distribution():
    for distro, length in (("humble", 24), ("jazzy", 16), ("kilted", 16)):
        gid = idl.struct("rmw_dds_common/msg/Gid", idl.gid_store(distro))
        assert len(gid(data=[7] * length).serialize()) == 4 + length
        assert idl.gid_bytes(distro) == length
    assert idl.gid_store("Humble") == "humble" and idl.gid_store("rolling") == "jazzy"


def test_an_unknown_distribution_or_type_is_an_error():
    from grl.errors import GrlError

    with pytest.raises(GrlError, match="no ROS 2 distribution 'hydro'.*humble"):
        idl.store("hydro")
    with pytest.raises(GrlError, match="unknown message type 'foo/msg/Bar'"):
        idl.struct("foo/msg/Bar")
    assert messages.known("geometry_msgs/msg/Twist")
