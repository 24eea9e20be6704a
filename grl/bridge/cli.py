"""`grl bridge` and `grl robot`: their arguments and what they do.

Both stop cleanly on Ctrl-C (or SIGTERM) at the next cycle boundary, print their
summary, and leave the robot with a zero command; a second Ctrl-C stops at once.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

from grl.errors import GrlError
from grl.progress import Status, stopping

from .middleware import (
    MIDDLEWARES,
    Middleware,
    check_node_name,
    close_within,
    domain_for,
    middleware_for,
)
from .session import DEFAULT_ENDPOINT

WAIT = 30.0  # seconds grl bridge waits for its robot by default


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Add `bridge` and `robot` to the `grl` command line."""
    _add_bridge(sub)
    _add_robot(sub)


def _add_bridge(sub: argparse._SubParsersAction) -> None:
    from grl.backends.cli import add_backend_option
    from grl.observe.options import add_options, add_questions

    b = sub.add_parser(
        "bridge", help="run a GRL program on a ROS 2 robot (zenoh-bridge, rmw_zenoh or dds)"
    )
    b.add_argument("file")
    b.add_argument(
        "--robot",
        default="turtlebot",
        metavar="PROFILE",
        help="a bundled robot profile (turtlebot) or a TOML profile file",
    )
    _session_arguments(b, "connect")
    _commander_arguments(b)
    b.add_argument("--hz", type=float, default=20.0, help="cycles a second (default 20)")
    add_backend_option(b)
    b.add_argument(
        "--seconds",
        type=float,
        default=None,
        help="stop after this long (default: run until Ctrl-C)",
    )
    _status_argument(b)
    add_options(b, record=True)  # --foxglove, --watch, --record FILE.mcap
    add_questions(b, history=True)  # --history S, --at C --why NAME / --value EXPR
    b.set_defaults(run=_bridge)


def _add_robot(sub: argparse._SubParsersAction) -> None:
    from grl.observe.options import add_options
    from grl.sim import noise_options

    r = sub.add_parser(
        "robot", help="serve the simulated robot as a ROS 2 robot (zenoh-bridge, rmw_zenoh or dds)"
    )
    r.add_argument(
        "--world",
        default="arena",
        help="a bundled world (arena, corridor, cluttered) or a JSON world file",
    )
    r.add_argument(
        "--robots",
        type=int,
        default=None,
        metavar="N",
        help="serve N robots in the one world, robot1 ... robotN, each in its own namespace "
        "and an obstacle to the others (the world needs N start poses; docs/bridge.md)",
    )
    _session_arguments(r, "listen")
    r.add_argument(
        "--rate",
        type=float,
        default=20.0,
        help="simulation steps and sensor messages a second (default 20)",
    )
    r.add_argument(
        "--seconds",
        type=float,
        default=None,
        help="stop after this long (default: run until Ctrl-C)",
    )
    _status_argument(r)
    add_options(r, record=True, watch=False)  # the robot's world, pose, scan and path
    noise_options(r)  # --noise, --seed: errors in the scan and the odometry
    r.set_defaults(run=_robot)


def robot_arguments(p: argparse.ArgumentParser) -> None:
    """`grl repl`'s options for driving a ROS 2 robot instead of the simulator."""
    p.add_argument(
        "--robot",
        default=None,
        metavar="PROFILE",
        help="drive a ROS 2 robot through the bridge, as this robot profile "
        "(turtlebot, or a TOML file; docs/bridge.md)",
    )
    _session_arguments(p, "connect")
    _commander_arguments(p)


def _status_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--status",
        type=float,
        default=10.0,
        metavar="S",
        help="seconds between status lines when standard error is not a terminal "
        "(default 10; on a terminal the line is redrawn in place; 0: none)",
    )


def _commander_arguments(p: argparse.ArgumentParser) -> None:
    """--shared and --wait: a bridge's, in grl bridge and grl repl --robot."""
    p.add_argument(
        "--wait",
        type=float,
        default=None,
        metavar="S",
        help=f"wait at most S seconds for the robot to be up (default {WAIT:g}; in grl "
        "bridge --seconds bounds the wait too)",
    )
    p.add_argument(
        "--shared",
        action="store_true",
        help="command the robot even if another commander drives it (the robot must "
        "arbitrate; docs/bridge.md)",
    )


def robot_options(args: argparse.Namespace) -> dict | None:
    """The bridge's options for `grl repl`, or None without --robot."""
    if args.robot is None:
        if args.connect or args.listen or args.namespace or args.scout or args.shared:
            raise GrlError(
                "--connect, --listen, --namespace, --scout and --shared need --robot PROFILE"
            )
        if args.wait is not None:
            raise GrlError("--wait needs --robot PROFILE")
        if args.middleware or args.domain is not None or args.node_name:
            raise GrlError("--middleware, --domain and --node-name need --robot PROFILE")
        return None
    ros = ros_options(args, "grl")
    return {
        "profile": args.robot,
        **endpoints(args, "connect", ros["middleware"]),
        "middleware": ros["middleware"].name,
        "domain": ros["domain"],
        "node_name": ros["node_name"],
        "namespace": args.namespace,
        "scout": args.scout,
        "shared": args.shared,
        "wait": _wait(args),
    }


def _session_arguments(p: argparse.ArgumentParser, default: str) -> None:
    p.add_argument(
        "--connect",
        action="append",
        default=[],
        metavar="ENDPOINT",
        help=f"a Zenoh endpoint to connect to (default for this command: "
        f"{'connect' if default == 'connect' else 'listen on'} {DEFAULT_ENDPOINT})",
    )
    p.add_argument(
        "--listen",
        action="append",
        default=[],
        metavar="ENDPOINT",
        help="a Zenoh endpoint to listen on",
    )
    p.add_argument(
        "--namespace",
        default="",
        metavar="NS",
        help="the robot's namespace: topics become NS/scan, NS/cmd_vel, ...",
    )
    p.add_argument(
        "--scout", action="store_true", help="find peers by multicast scouting (off unless asked)"
    )
    p.add_argument(
        "--middleware",
        default=None,
        metavar="NAME",
        help=f"what the robot speaks: {', '.join(MIDDLEWARES)} (default: the one "
        "RMW_IMPLEMENTATION names, else zenoh-bridge; docs/bridge.md)",
    )
    p.add_argument(
        "--domain",
        type=int,
        default=None,
        metavar="N",
        help="the ROS domain id on dds and rmw_zenoh (default: ROS_DOMAIN_ID, else 0)",
    )
    p.add_argument(
        "--node-name",
        default=None,
        metavar="NAME",
        help="grl's ROS node name on dds and rmw_zenoh (default: grl; grl robot: grl_robot)",
    )


def ros_options(args: argparse.Namespace, node_name: str) -> dict:
    """The middleware (--middleware, else RMW_IMPLEMENTATION, else zenoh-bridge), the domain
    and the node name, each checked against what the middleware has."""
    entry = middleware_for(args.middleware, os.environ)
    if not entry.domains and args.domain is not None:
        raise GrlError(
            f"--domain means nothing on {entry.name}: zenoh-bridge-ros2dds has the "
            "domain of its DDS side (its own -d option)"
        )
    if not entry.nodes and args.node_name is not None:
        raise GrlError(
            f"--node-name means nothing on {entry.name}: grl is no ROS node there "
            "(zenoh-bridge-ros2dds is)"
        )
    return {
        "middleware": entry,
        "domain": domain_for(args.domain, os.environ) if entry.domains else 0,
        "node_name": check_node_name(args.node_name or node_name),
    }


def endpoints(
    args: argparse.Namespace, default: str, entry: Middleware | None = None
) -> dict[str, list[str]]:
    """The endpoints the user gave, or the middleware's default one (a robot listens on
    it where the middleware says so)."""
    connect = [e for text in args.connect for e in text.split(",") if e]
    listen = [e for text in args.listen for e in text.split(",") if e]
    endpoint = DEFAULT_ENDPOINT if entry is None else entry.endpoint
    if entry is not None and endpoint is None and (connect or listen):
        raise GrlError(f"--connect and --listen mean nothing on {entry.name}: it finds its peers")
    if not connect and not listen and endpoint is not None:
        listens = default == "listen" and (entry is None or entry.robot_listens)
        (listen if listens else connect).append(endpoint)
    return {"connect": connect, "listen": listen}


def _where(ends: dict[str, list[str]], namespace: str, ros: dict | None = None) -> str:
    parts = [f"{how} {' '.join(e)}" for how, e in ends.items() if e]
    if ros is not None and ros["middleware"].nodes:
        ns = namespace.strip("/")
        node = f"/{ns}/{ros['node_name']}" if ns else f"/{ros['node_name']}"
        parts.insert(0, f"{ros['middleware'].name}, domain {ros['domain']}, node {node}")
        return ", ".join(parts)
    return ", ".join(parts) + (f", namespace {namespace.strip('/')}" if namespace else "")


def _bridge(args: argparse.Namespace) -> int:
    from grl import Runtime
    from grl.observe.options import answer_questions, check_questions

    from .bridge import Bridge
    from .profile import load_profile

    if not args.hz > 0:
        raise GrlError(f"--hz must be positive, not {args.hz:g}")
    if args.seconds is not None and not args.seconds > 0:
        raise GrlError(f"--seconds must be positive, not {args.seconds:g}")
    check_questions(args)
    wait = _wait(args)
    shown = _status(args)
    profile = load_profile(args.robot)  # a bad profile stops here, before any network
    rt = Runtime(dt=1.0 / args.hz, backend=args.backend)
    rt.load(args.file)
    if args.history:  # what --at asks about when the run is over
        rt.keep_history(args.history, hz=args.hz)
    ros = ros_options(args, "grl")
    ends = endpoints(args, "connect", ros["middleware"])
    started = time.monotonic()  # --seconds bounds the whole run, the wait included
    bridge = Bridge(
        rt,
        profile,
        ends,
        namespace=args.namespace,
        hz=args.hz,
        scout=args.scout,
        wait=wait if args.seconds is None else min(wait, args.seconds),
        shared=args.shared,
        report=shown.note,
        **ros,
    )
    seconds = (
        None if args.seconds is None else max(0.0, args.seconds - (time.monotonic() - started))
    )
    where = _where(ends, args.namespace, ros)
    status, observer = _run_bridge(args, bridge, shown, seconds, where)
    print("\n".join(bridge.summary()), flush=True)
    if observer is not None and args.record:
        print(f"recorded {rt.cycle} cycles to {args.record}", flush=True)
    answer_questions(args, rt.history, sys.stdout)
    silent = _never_heard(bridge)
    if silent and status == 0:  # a robot that never answered is not a run that went well
        print(
            f"error: no robot at {where}: nothing came on "
            f"{', '.join(silent)} in the whole run: is it up?",
            file=sys.stderr,
            flush=True,
        )
        status = 1
    return status


def _run_bridge(args: argparse.Namespace, bridge, shown, seconds: float | None, where: str):
    """Run the bridge until --seconds, Ctrl-C or a fault: (exit status, observer). The
    bridge is closed however this ends (a bad --watch as well)."""
    from grl.errors import ProgramExit

    rt, profile = bridge.rt, bridge.profile
    observer = None
    status = 0
    try:
        rt.on_output(next(iter(bridge.writers)), lambda value: shown.update(bridge.status_line))
        observer = _observer(args, rt, f"grl bridge, robot {profile.name}")
        print(f"bridge: {args.file} on {profile.name} ({where}) at {args.hz:g} Hz", flush=True)
        for line in bridge.mapping():
            print(f"  {line}", flush=True)
        with stopping() as stop:
            try:
                bridge.run(args.hz, seconds, stop)
            except ProgramExit as e:
                status = e.status
            except GrlError as e:  # the robot has its zero command; say why it stopped
                print(e.format(), file=sys.stderr, flush=True)
                status = 1
    finally:
        bridge.close()
        shown.close()
        if observer is not None:
            observer.close()
    return status, observer


def _never_heard(bridge) -> list[str]:
    """The topics of the program's inputs when none of them brought any message at all
    (not even a malformed one or one without a valid reading): the robot was never
    reached. Empty when one did, or when the program reads no topic."""
    topics = [t for t in bridge.topics.values() if t.readers]
    if any(t.messages or t.malformed or t.failed for t in topics):
        return []
    return [t.topic for t in topics]


def _wait(args: argparse.Namespace) -> float:
    """--wait's seconds (WAIT unless given)."""
    if args.wait is None:
        return WAIT
    if not args.wait >= 0:
        raise GrlError(f"--wait must be a number of seconds, 0 or more, not {args.wait:g}")
    return args.wait


def _status(args: argparse.Namespace) -> Status:
    """The run's status line (and where its reports go), on standard error."""
    if not args.status >= 0:
        raise GrlError(f"--status must be a number of seconds, 0 or more, not {args.status:g}")
    return Status("status", every=args.status)


def _observer(args: argparse.Namespace, rt, host: str):
    """`--record FILE.mcap` / `--foxglove`: the grl channels of each cycle (the runtime's
    own loop runs here, so the Observer follows it through an output's callback)."""
    if not (args.record or args.foxglove):
        return None
    from grl.observe import Observer

    observer = Observer(
        rt,
        record=args.record or None,
        serve=args.foxglove,
        watch=args.watch,
        program=args.file,
        host=host,
    )
    outputs = [d.name for d in rt.definitions() if d.role == "output"]
    if outputs:
        rt.on_output(outputs[0], lambda value: observer.publish())
    if observer.server is not None:
        print(f"foxglove: {observer.server.url}", file=sys.stderr, flush=True)
    return observer


def _robot(args: argparse.Namespace) -> int:
    from grl.sim import Noise, load_world

    from .robot import RobotServer

    if args.seconds is not None and not args.seconds > 0:
        raise GrlError(f"--seconds must be positive, not {args.seconds:g}")
    shown = _status(args)
    world = load_world(args.world)
    ros = ros_options(args, "grl_robot")
    ends = endpoints(args, "listen", ros["middleware"])
    if args.robots is not None:  # several robots in one world (grl/bridge/fleet.py)
        from .fleet import serve_fleet

        return serve_fleet(args, world, ros, ends, shown, _where(ends, "robotK", ros))

    tell = shown.note
    transport = ros["middleware"].open(
        **ends,
        scout=args.scout,
        wait=tell,
        session=None,
        domain=ros["domain"],
        namespace=args.namespace.strip("/"),
        node_name=ros["node_name"],
        report=tell,
    )
    observer = None
    server: RobotServer | None = None
    try:
        server = RobotServer(
            world, transport, namespace=args.namespace, rate=args.rate, report=shown.note
        )
        if args.noise is not None:
            server.noise = Noise(args.noise, args.seed)
        server.watchers.append(lambda n, t: shown.update(server.status_line))
        observer = _robot_observer(args, server)
        k = server.keys
        print(
            f"robot: the simulated robot in {world.name} ({_where(ends, args.namespace, ros)}): "
            f"publishes {k['scan']}, {k['odom']}, {k['bumper']}; obeys {k['cmd_vel']}",
            flush=True,
        )
        with stopping() as stop:
            server.run(args.seconds, stop)
    finally:
        shown.close()
        if observer is not None:
            observer.close()
        closes = [transport.close] if server is None else [server.close, transport.close]
        close_within("the robot's connection", tell, *closes)
    print("\n".join(server.summary()), flush=True)
    if observer is not None and args.record:
        print(f"recorded {observer.cycles} cycles to {args.record}", flush=True)
    return 0


def _robot_observer(args: argparse.Namespace, server):
    """`grl robot --record FILE.mcap` / `--foxglove`: the served robot's world, pose,
    scan and path (no program runs here, so no inputs, outputs or plans), each time it
    publishes its sensors."""
    if not (args.record or args.foxglove):
        return None
    from grl.observe import Observer, watch_simulation

    observer = Observer(
        record=args.record or None,
        serve=args.foxglove,
        host=f"grl robot, world {server.world.name}",
        dt=1.0 / server.rate,
    )
    watch_simulation(observer, server, lidar=True)
    server.watchers.append(observer.publish)
    if observer.server is not None:
        print(f"foxglove: {observer.server.url}", file=sys.stderr, flush=True)
    return observer
