"""`grl robot --robots N`: N simulated robots in one world, served as `robot1` ... `robotN`,
each in its own namespace (robot2/scan, robot2/cmd_vel, ...), each an obstacle to the others
(grl.sim.fleet); `grl bridge --namespace robot2` drives one of them (docs/bridge.md, "Several
robots").

Each robot is a RobotServer of its own: it obeys only its own cmd_vel, stops on its own when
that has been silent for COMMAND_TIMEOUT, and hears its own commanders. All are stepped by
one real-time loop (grl.bridge.robot.serve), so they share one clock and one world. On a
Zenoh middleware (zenoh-bridge, rmw_zenoh) the robots share one Zenoh session (one listener
on one endpoint) and each is its own transport on it (on rmw_zenoh its own ROS node,
/robotK/grl_robot); on DDS each robot is its own participant and node.
"""

from __future__ import annotations

import argparse
import threading
from collections.abc import Callable
from contextlib import ExitStack
from typing import Any

from grl.errors import GrlError
from grl.progress import Status, stopping
from grl.sim import Fleet, Noise, World

from .middleware import Middleware, Transport, close_within
from .robot import RobotServer, serve


def namespaces(count: int) -> list[str]:
    """The fleet's namespaces: robot1 ... robotN."""
    return [f"robot{k}" for k in range(1, count + 1)]


class FleetServer:
    """The robots of `fleet`, robot k on `transports[k]` in namespace robot{k+1}."""

    def __init__(
        self,
        fleet: Fleet,
        transports: list[Transport],
        rate: float = 20.0,
        report: Callable[[str], None] | None = None,
    ) -> None:
        if len(transports) != len(fleet.robots):
            raise ValueError("one transport per robot")
        self.fleet = fleet
        self.world = fleet.world
        self.servers = [
            RobotServer(view, transport, namespace=ns, rate=rate, report=report, robot=robot)
            for view, transport, ns, robot in zip(
                fleet.worlds, transports, namespaces(len(transports)), fleet.robots, strict=True
            )
        ]

    def run(self, seconds: float | None = None, stop: threading.Event | None = None) -> None:
        """Serve every robot in real time until `seconds` have passed or `stop` is set."""
        serve(self.servers, seconds, stop, self.settle)

    def settle(self) -> None:
        """After a step's moves: the fleet's contacts, and each robot another ran into
        measured again (its bumper pressed: contact, 0 mm, in its closest approach)."""
        self.fleet.settle()
        for server in self.servers:
            if server.robot.bumper:
                server.approach.update(server.world, server.robot, server.elapsed())

    def status_line(self) -> str:
        """Each robot's status line, `robot1: 20.0 Hz, ... | robot2: ...`."""
        return " | ".join(f"{s.namespace}: {s.status_line()}" for s in self.servers)

    def summary(self) -> list[str]:
        """Each robot's summary under its name."""
        lines = []
        for server in self.servers:
            lines.append(f"{server.namespace}:")
            lines.extend(f"  {line}" for line in server.summary())
        return lines

    def close(self) -> None:
        for server in self.servers:
            server.close()


def open_transports(
    entry: Middleware,
    count: int,
    ends: dict[str, list[str]],
    close: ExitStack,
    *,
    scout: bool,
    wait: Callable[[str], None] | None,
    domain: int,
    node_name: str,
    report: Callable[[str], None],
) -> list[Transport]:
    """One transport per robot, in namespaces robot1 ... robotN, each closed by `close`.
    A middleware with endpoints is a Zenoh one: the robots share one session (a robot
    that listens can listen on its endpoint once), each robot a transport on it."""
    session = None
    if entry.endpoint is not None:
        from .session import open_session

        session = open_session(ends["connect"], ends["listen"], scout, wait)
        close.callback(session.close)
        ends = {"connect": [], "listen": []}
    opened: list[Transport] = []
    for ns in namespaces(count):
        transport = entry.open(
            **ends,
            scout=scout,
            wait=wait,
            session=session,
            domain=domain,
            namespace=ns,
            node_name=node_name,
            report=report,
        )
        close.callback(transport.close)
        opened.append(transport)
    return opened


def serve_fleet(
    args: argparse.Namespace,
    world: World,
    ros: dict[str, Any],
    ends: dict[str, list[str]],
    shown: Status,
    where: str,
) -> int:
    """`grl robot --robots N`: serve until --seconds or Ctrl-C, then each robot's summary."""
    if args.namespace:
        raise GrlError(
            "--namespace names one robot; --robots N serves robot1 ... robotN (each its own "
            "namespace)"
        )
    if args.record or args.foxglove:
        raise GrlError("--record and --foxglove show one robot: not with --robots")
    fleet = Fleet(world, args.robots)  # too few start poses: an error before any network
    entry: Middleware = ros["middleware"]
    close = ExitStack()  # every robot's connection, closed however the run ends
    try:
        transports = open_transports(
            entry,
            args.robots,
            ends,
            close,
            scout=args.scout,
            wait=shown.note,
            domain=ros["domain"],
            node_name=ros["node_name"],
            report=shown.note,
        )
        server = FleetServer(fleet, transports, rate=args.rate, report=shown.note)
        close.callback(server.close)
        if args.noise is not None:  # robot k's errors from seed + k - 1: each its own
            for k, s in enumerate(server.servers):
                s.noise = Noise(args.noise, args.seed + k)
        first = server.servers[0]
        first.watchers.append(lambda n, t: shown.update(server.status_line))
        names = ", ".join(s.namespace for s in server.servers)
        print(
            f"robot: {args.robots} simulated robots in {world.name} ({where}): {names}; "
            "each publishes NS/scan, NS/odom, NS/bumper and obeys NS/cmd_vel",
            flush=True,
        )
        try:
            with stopping() as stop:
                server.run(args.seconds, stop)
        finally:
            shown.close()
    finally:
        close_within("the robots' connections", shown.note, close.close)
    print("\n".join(server.summary()), flush=True)
    return 0


__all__ = ["FleetServer", "namespaces", "open_transports", "serve_fleet"]
