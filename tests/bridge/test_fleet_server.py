"""The fleet's robot server in one process, on a transport that keeps what it is given:
each robot obeys only its own cmd_vel, and a contact is a collision for both robots, each
with a closest approach of 0 mm (contact)."""

from __future__ import annotations

import math

from grl.bridge import messages
from grl.bridge.fleet import FleetServer
from grl.sim import Fleet
from grl.sim.world import world_from_dict

TWIST = "geometry_msgs/msg/Twist"


class Wire:
    """A transport: what is published is kept by topic; subscribers' callbacks by topic."""

    name = "wire"

    def __init__(self) -> None:
        self.sent: dict[str, list[bytes]] = {}
        self.callbacks: dict[str, object] = {}

    def publisher(self, topic, msgtype, qos):
        wire = self

        class Publisher:
            def put(self, data: bytes) -> None:
                wire.sent.setdefault(topic, []).append(data)

            def undeclare(self) -> None:
                pass

        return Publisher()

    def subscriber(self, topic, msgtype, qos, callback):
        self.callbacks[topic] = callback
        return self

    def undeclare(self) -> None:
        pass

    def publishers_of(self, topic):
        return []

    def close(self) -> None:
        pass


def command(wire: Wire, topic: str, translation: float) -> None:
    twist = messages.new_message(TWIST)
    twist.linear.x = translation
    wire.callbacks[topic](messages.encode(twist, TWIST))


def test_a_robot_driven_into_another_counts_a_collision_and_a_contact_for_both():
    world = world_from_dict(
        {"size": [4000, 4000], "start": [[1000, 2000, 0.0], [2000, 2000, math.pi]]}, "box"
    )
    wires = [Wire(), Wire()]
    server = FleetServer(Fleet(world, 2), wires, report=lambda text: None)
    one, two = server.servers
    for _ in range(
        40
    ):  # robot1 drives at robot2 at 0.45 m/s for 2 s (it stops 15 mm short); robot2 is not told
        command(wires[0], "/robot1/cmd_vel", 0.45)
        for s in server.servers:
            s.move(0.05)
        server.settle()
        for s in server.servers:
            s.publish()
    assert (one.commands, two.commands) == (40, 0)
    assert (one.robot.collisions, two.robot.collisions) == (1, 1)
    assert one.approach.distance == two.approach.distance == 0.0
    assert (two.robot.x, two.robot.y) == (2000.0, 2000.0)
    bumper = messages.decode(wires[1].sent["/robot2/bumper"][-1], "std_msgs/msg/Bool")
    assert bumper.data is True  # robot2's own bumper, as it publishes it
    assert "robot1:" in server.summary() and "  collisions: 1" in server.summary()
