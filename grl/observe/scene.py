"""The simulator's own channels, so Foxglove's 3D panel shows the room and the robot.

  /grl/world   foxglove.SceneUpdate: walls and obstacles (latched: sent once, and again
               to each viewer that subscribes)
  /grl/pose    foxglove.PoseInFrame: the robot after each cycle
  /grl/sonar   foxglove.LaserScan: the ranges the cycle read, from the robot's centre
  /grl/path    foxglove.SceneUpdate: the path so far, one short line per PATH_EVERY
               cycles (entities path/0, path/1, ...); a late viewer gets the whole path

Everything is in the frame "world", in metres (the simulator's millimetres / 1000).
"""

from __future__ import annotations

from .observer import Observer, Topic

PATH_EVERY = 20  # cycles per path segment
PATH_POINTS = 8000  # the whole path kept for a late viewer, thinned as it grows
WALLS = (0.9, 0.9, 0.9, 1.0)
PATH = (0.2, 0.6, 1.0, 1.0)


def watch_simulation(observer: Observer, sim, lidar: bool = False) -> None:
    """Publish `sim`'s world, robot pose, sonar and path on `observer`'s channels.

    `sim` is a grl.sim.Simulation, or any host with its `world`, `robot` and the last
    cycle's `readings` (mm, an array): the simulator's sonar, read from the robot's edge
    at the pose before the cycle moved it, or with `lidar` a scan from the robot's
    centre at the pose it has now (grl robot's 360 beams)."""
    SimulationView(observer, sim, lidar)


class SimulationView:
    """Gathers the robot's payloads after each cycle (an Observer extra)."""

    def __init__(self, observer: Observer, sim, lidar: bool = False) -> None:
        self.obs = observer
        self.sim = sim
        self.lidar = lidar
        self.world = Topic(observer, "scene", "/grl/world")
        self.pose = Topic(observer, "pose", "/grl/pose")
        self.sonar = Topic(observer, "scan", "/grl/sonar")
        self.path = PathTopic(observer, "scene", "/grl/path")
        self.path.view = self
        r = sim.robot
        self.points: list[tuple[float, float]] = [(r.x, r.y)]
        self.segment: list[tuple[float, float]] = []
        self.segments = 0
        self.sensed_at = (r.x, r.y, r.heading)  # where this cycle's sonar read
        w = sim.world
        walls = [(x, y) for x1, y1, x2, y2 in w.walls.tolist() for x, y in ((x1, y1), (x2, y2))]
        self.world.log(
            (
                0.0,
                f"world/{w.name}",
                [(False, walls, 0.04, WALLS)],
                [tuple(o) for o in w.obstacles.tolist()],
            ),
            0,
        )
        observer.extras.append(self.publish)

    def publish(self, cycle: int, t: float, ns: int) -> None:
        r = self.sim.robot
        x, y, heading = r.x, r.y, r.heading
        self.pose.log((t, x, y, heading), ns)
        ranges = self.sim.readings  # the sonar's from the robot's edge: plus its radius
        if self.lidar:
            self.sonar.log((t, x, y, heading, ranges.tobytes(), 0.0), ns)
        elif ranges is not None:
            self.sonar.log((t, *self.sensed_at, ranges.tobytes(), r.radius), ns)
        self.sensed_at = (x, y, heading)  # the next cycle senses from here
        self.segment.append((x, y))
        if len(self.segment) >= PATH_EVERY:
            start = self.points[-1]
            self.points.extend(self.segment)
            if len(self.points) > PATH_POINTS:
                self.points = self.points[::2]
            self.path.log(_path(t, f"path/{self.segments}", [start, *self.segment]), ns)
            self.segments += 1
            self.segment = []

    def whole_path(self) -> tuple:
        return _path(self.obs.now, "path/all", self.points + self.segment)


class PathTopic(Topic):
    """A late viewer gets the whole path so far, not only the last segment."""

    view: SimulationView

    def resend(self) -> None:
        if self.live is not None:
            from .encode import encode

            self.live.log(
                encode("scene", self.view.whole_path()), log_time=round(self.view.obs.now * 1e9)
            )


def _path(t: float, entity: str, points: list) -> tuple:
    return (t, entity, [(True, points, 0.02, PATH)], [])
