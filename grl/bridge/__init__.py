"""A host that connects a Runtime to ROS 2 robots (docs/bridge.md), over any middleware of
grl.bridge.middleware's table (zenoh-bridge, rmw_zenoh, dds).

`Bridge(runtime, profile, session_or_endpoints)` runs a program on a robot that a
profile describes; `RobotServer` serves the simulated robot the same way (`grl
robot`). The names are imported on first use, and Zenoh and rosbags (the `ros`
extra) only when a session is opened or a message is made, so the command line
and `import grl.bridge` need neither.
"""

_HOMES = {
    "Bridge": "bridge",
    "Profile": "profile",
    "bundled": "profile",
    "load_profile": "profile",
    "parse_profile": "profile",
    "Middleware": "middleware",
    "MIDDLEWARES": "middleware",
    "RobotServer": "robot",
    "middleware_for": "middleware",
    "open_session": "session",
    "open_transport": "middleware",
    "register": "middleware",
    "topic_key": "session",
}

__all__ = sorted(_HOMES)


def __getattr__(name: str) -> object:
    if name in _HOMES:
        from importlib import import_module

        return getattr(import_module(f"grl.bridge.{_HOMES[name]}"), name)
    raise AttributeError(f"module 'grl.bridge' has no attribute {name!r}")
