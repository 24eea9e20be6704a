"""The REPL on a ROS 2 robot: the bridge as the session's host (`grl repl --robot`).

The robot is driven once the program defines one of the profile's outputs (`base`);
after every redefinition the profile is bound to the program again. While the loop
is paused (`,pause`, a failed cycle, a non-finite command) the bridge holds the robot
with zero commands (docs/bridge.md).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from grl import GrlError

if TYPE_CHECKING:
    from grl.bridge import Bridge


class RobotHost:
    """A Zenoh session to the robot, and the bridge of the session's current runtime."""

    def __init__(self, options: dict, hz: float, write: Callable[[str], None]) -> None:
        from grl.bridge import load_profile, open_transport

        self.options = options
        self.hz = hz
        self.write = write
        self.profile = load_profile(options.get("profile", "turtlebot"))
        self.session = open_transport(  # the middleware's connection, the bridges' in turn
            options.get("middleware", "zenoh-bridge"),
            connect=options.get("connect", ()),
            listen=options.get("listen", ()),
            scout=options.get("scout", False),
            wait=write,
            wait_s=options.get("wait"),  # then "no robot at ...": the session has none
            session=None,
            domain=options.get("domain", 0),
            namespace=options.get("namespace", "").strip("/"),
            node_name=options.get("node_name", "grl"),
            report=write,
        )
        self.bridge: Bridge | None = None

    def attach(self, rt, starting: bool = False) -> None:
        """Drive the robot with `rt` once it defines an output of the profile."""
        from grl.bridge import Bridge

        if self.bridge is not None and self.bridge.rt is rt:
            with rt.lock:
                self.bridge.relink()
            return
        if self.bridge is not None:  # a fresh runtime (,reset): a fresh bridge
            self.bridge.close()
            self.bridge = None
        defined = {d.name for d in rt.definitions() if d.role == "output"}
        if not defined & set(self.profile.outputs):
            if starting:
                self.write(
                    "running without the robot until the program defines "
                    + " or ".join(self.profile.outputs)
                )
            return
        with rt.lock:
            self.bridge = Bridge(
                rt,
                self.profile,
                self.session,
                namespace=self.options.get("namespace", ""),
                hz=self.hz,
                report=self.write,
                shared=self.options.get("shared", False),
            )
        mapping = self.bridge.mapping()
        self.write(f"the robot ({self.profile.name}) is driven now: " + "; ".join(mapping))

    def step(self) -> bool:
        """One cycle on the robot; False if there is no bridge yet."""
        if self.bridge is None:
            return False
        self.bridge.step()
        return True

    def close(self) -> None:
        from grl.bridge import close_within

        try:
            if self.bridge is not None:
                self.bridge.close()  # its zero command, then its own part of the connection
        finally:
            self.bridge = None
            close_within("the robot's connection", self.write, self.session.close)


def start(
    options: dict | None, hz: float, write: Callable[[str], None], error: Callable[[GrlError], None]
) -> RobotHost | None:
    """The robot host, or None (the error reported) if the profile or session fails."""
    if not options:
        return None
    try:
        return RobotHost(options, hz, write)
    except GrlError as e:
        error(e)
        return None
