"""DDS types of ROS 2 messages: one `cyclonedds` IDL struct per message type, generated.

ROS 2 names a message type on DDS `<pkg>::msg::dds_::<Name>_`
(`geometry_msgs::msg::dds_::Twist_`) and declares one struct per nested type
(`geometry_msgs::msg::dds_::Vector3_`, `builtin_interfaces::msg::dds_::Time_`). The
structs here are generated from rosbags' message definitions (grl/bridge/messages.py's
typestore, or another distribution's), never written by hand, so every type a profile
may name has one, and its CDR is byte for byte rosbags' (tests/bridge/test_dds_types.py).

`cyclonedds` is imported only here and in grl/bridge/dds.py, and only when a DDS type
is first asked for, so the rest of grl runs without it.
"""

from __future__ import annotations

from functools import cache
from typing import Any

from grl.errors import GrlError

from . import messages
from .messages import _ARRAY, _BASE, _NAME, _SEQUENCE

DDS_EXTRA = "the DDS middleware needs the ros extra: pip install 'grl[ros]' (cyclonedds)"

# ROS 2's rosidl maps a .msg `byte` to IDL octet and `char` to uint8 (both one byte in CDR)
_BASES = {
    "byte": "byte",
    "char": "uint8",
    **{n: n for n in ("int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64")},
    "float32": "float32",
    "float64": "float64",
}

# Distributions whose rmw_dds_common/msg/Gid holds 24 bytes (16 from Iron on): the discovery
# message on ros_discovery_info differs, everything a profile names does not.
_OLD_GID = ("foxy", "galactic", "humble")


def cyclonedds_module():
    """The cyclonedds package, or a one-line error saying how to install it."""
    try:
        import cyclonedds.idl
        import cyclonedds.idl.types
    except ImportError:
        raise GrlError(DDS_EXTRA) from None
    return cyclonedds


def dds_type_name(msgtype: str) -> str:
    """The DDS type name of a ROS 2 message type: `geometry_msgs::msg::dds_::Twist_`."""
    package, kind, name = msgtype.split("/")
    return f"{package}::{kind}::dds_::{name}_"


@cache
def store(distro: str = ""):
    """The rosbags typestore of a ROS 2 distribution ("humble", "jazzy", "kilted"), or
    grl's own (messages.typestore()) for ""."""
    if not distro:
        return messages.typestore()
    from rosbags.typesys import Stores, get_typestore

    name = f"ROS2_{distro.upper()}"
    if name not in Stores.__members__:
        known = sorted(s[5:].lower() for s in Stores.__members__ if s.startswith("ROS2_"))
        raise GrlError(f"no ROS 2 distribution {distro!r} (known: {', '.join(known)})")
    return get_typestore(Stores[name])


def gid_store(distro: str) -> str:
    """The typestore whose rmw_dds_common/msg/Gid a distribution's rmw uses ("humble": 24
    bytes; "jazzy": 16 bytes, as every later one)."""
    return "humble" if distro.lower() in _OLD_GID else "jazzy"


def gid_bytes(distro: str) -> int:
    """How many bytes a distribution's rmw_dds_common/msg/Gid holds (24 or 16)."""
    fields = dict(store(gid_store(distro)).fielddefs["rmw_dds_common/msg/Gid"][1])
    return fields["data"][1][1]  # an array (of char): (item, length)


@cache
def struct(msgtype: str, distro: str = "") -> Any:
    """The IDL struct class of `msgtype` in that distribution's definitions (see store)."""
    cdds = cyclonedds_module()
    types = cdds.idl.types
    defs = store(distro).fielddefs
    if msgtype not in defs:
        raise GrlError(f"unknown message type {msgtype!r}")
    fields = {name: _field_type(desc, distro, types) for name, desc in defs[msgtype][1]}
    return cdds.idl.make_idl_struct(msgtype.split("/")[-1] + "_", dds_type_name(msgtype), fields)


def _field_type(desc: tuple, distro: str, types) -> Any:
    kind, rest = desc
    if kind == _BASE:
        base, bound = rest
        if base == "string":
            return types.bounded_str[bound] if bound else str
        if base == "bool":
            return bool
        return getattr(types, _BASES[base])
    if kind == _NAME:
        return struct(rest, distro)
    inner, size = rest
    item = _field_type(inner, distro, types)
    if kind == _ARRAY:
        return types.array[item, size]
    assert kind == _SEQUENCE
    return types.sequence[item, size] if size else types.sequence[item]
