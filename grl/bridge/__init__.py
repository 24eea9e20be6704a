"""A host that connects a Runtime to ROS 2 robots (docs/bridge.md), over any middleware of
grl.bridge.middleware's table (zenoh-bridge, rmw_zenoh, dds).

`Bridge(runtime, profile, session_or_endpoints)` runs a program on a robot that a
profile describes; `RobotServer` serves the simulated robot the same way (`grl
robot`). The names are imported on first use, and Zenoh and rosbags (the `ros`
extra) only when a session is opened or a message is made, so the command line
and `import grl.bridge` need neither.
"""

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # what __getattr__ hands out, as the type checker should see it
    from grl.bridge.bridge import Bridge
    from grl.bridge.middleware import (
        MIDDLEWARES,
        Middleware,
        close_within,
        middleware_for,
        open_transport,
        register,
    )
    from grl.bridge.profile import Profile, bundled, load_profile, parse_profile
    from grl.bridge.robot import RobotServer
    from grl.bridge.session import open_session, topic_key

_HOMES = {
    "Bridge": "bridge",
    "Profile": "profile",
    "bundled": "profile",
    "load_profile": "profile",
    "parse_profile": "profile",
    "Middleware": "middleware",
    "MIDDLEWARES": "middleware",
    "close_within": "middleware",
    "RobotServer": "robot",
    "middleware_for": "middleware",
    "open_session": "session",
    "open_transport": "middleware",
    "register": "middleware",
    "topic_key": "session",
}

__all__ = [
    "Bridge",
    "MIDDLEWARES",
    "Middleware",
    "Profile",
    "RobotServer",
    "bundled",
    "close_within",
    "load_profile",
    "middleware_for",
    "open_session",
    "open_transport",
    "parse_profile",
    "register",
    "topic_key",
]
assert sorted(__all__) == sorted(_HOMES)  # one list of names, checked where it is made


def __getattr__(name: str) -> object:
    if name in _HOMES:
        from importlib import import_module

        return getattr(import_module(f"grl.bridge.{_HOMES[name]}"), name)
    raise AttributeError(f"module 'grl.bridge' has no attribute {name!r}")
