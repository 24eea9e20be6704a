"""The simulated world: walls (line segments) and round obstacles, in millimetres.

A world file is JSON:

    {"name": "arena", "size": [4000, 4000],
     "walls": [[x1, y1, x2, y2], ...],
     "obstacles": [[x, y, radius], ...],
     "start": [x, y, heading]}

`start` may instead be a list of poses, `[[x, y, heading], ...]`: one robot's start
each, for `grl robot --robots N` (grl.sim.fleet); the first is the start of a single robot.

`load_world(name_or_path)` takes a bundled world's name (see `BUNDLED`) or a path.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from grl.errors import GrlError

WORLDS_DIR = Path(__file__).resolve().parent / "worlds"


@dataclass
class World:
    name: str
    size: tuple[float, float]
    walls: np.ndarray  # (n, 4): x1 y1 x2 y2
    obstacles: np.ndarray  # (m, 3): x y r
    start: tuple[float, float, float] = (0.0, 0.0, 0.0)
    extra: dict = field(default_factory=dict)
    starts: tuple[tuple[float, float, float], ...] = ()  # every start pose; () is (start,)

    def ray_distances(self, x: float, y: float, angles: np.ndarray, max_range: float) -> np.ndarray:
        """Distance from (x, y) along each angle to the nearest wall or obstacle."""
        dx, dy = np.cos(angles), np.sin(angles)
        best = np.full(angles.shape, max_range, dtype=float)
        if len(self.walls):
            x1, y1, x2, y2 = (self.walls[:, i][None, :] for i in range(4))
            ex, ey = x2 - x1, y2 - y1
            rx, ry = dx[:, None], dy[:, None]
            denom = rx * ey - ry * ex
            with np.errstate(divide="ignore", invalid="ignore"):
                t = ((x1 - x) * ey - (y1 - y) * ex) / denom
                u = ((x1 - x) * ry - (y1 - y) * rx) / denom
            hit = (np.abs(denom) > 1e-12) & (t >= 0) & (u >= 0) & (u <= 1)
            t = np.where(hit, t, np.inf)
            best = np.minimum(best, t.min(axis=1))
        if len(self.obstacles):
            cx, cy, r = (self.obstacles[:, i][None, :] for i in range(3))
            ox, oy = x - cx, y - cy
            b = ox * dx[:, None] + oy * dy[:, None]
            c = ox * ox + oy * oy - r * r
            disc = b * b - c
            with np.errstate(invalid="ignore"):
                t = -b - np.sqrt(disc)
            t = np.where((disc >= 0) & (t >= 0), t, np.inf)
            best = np.minimum(best, t.min(axis=1))
        return best

    def distance(self, x: float, y: float) -> float:
        """How far (x, y) is from the nearest wall or obstacle's edge (negative inside
        an obstacle)."""
        best = np.inf
        if len(self.walls):
            x1, y1, x2, y2 = (self.walls[:, i] for i in range(4))
            ex, ey = x2 - x1, y2 - y1
            length2 = ex * ex + ey * ey
            with np.errstate(divide="ignore", invalid="ignore"):
                u = np.clip(((x - x1) * ex + (y - y1) * ey) / length2, 0.0, 1.0)
            u = np.where(length2 > 0, u, 0.0)
            best = float(np.sqrt(np.min((x1 + u * ex - x) ** 2 + (y1 + u * ey - y) ** 2)))
        if len(self.obstacles):
            cx, cy, r = (self.obstacles[:, i] for i in range(3))
            best = min(best, float(np.min(np.hypot(cx - x, cy - y) - r)))
        return best

    def collides(self, x: float, y: float, radius: float) -> bool:
        """Whether a disc of `radius` at (x, y) touches a wall or an obstacle."""
        return self.distance(x, y) < radius


KEYS = ("name", "size", "walls", "obstacles", "start")


def world_from_dict(d: dict, name: str = "world") -> World:
    """A World from a world file's data, checked item by item.

    `size` [width, height] is the world's boundary: its four edges are walls whether
    the file lists them or not, so no robot leaves the world."""
    if not isinstance(d, dict):
        raise GrlError(f"world {name}: a world file holds one JSON object, not {type(d).__name__}")
    unknown = [k for k in d if k not in KEYS]
    if unknown:
        raise GrlError(f"world {name}: unknown key {unknown[0]!r} (a world has {', '.join(KEYS)})")
    size = _numbers(d.get("size", [4000, 4000]), 2, f"world {name}: size", "[width, height]")
    if size[0] <= 0 or size[1] <= 0:
        raise GrlError(f"world {name}: size must be two lengths above zero, not {list(size)}")
    walls = [
        _numbers(w, 4, f"world {name}: walls[{i}]", "[x1, y1, x2, y2]")
        for i, w in enumerate(_items(d.get("walls", []), f"world {name}: walls"))
    ]
    obstacles = [
        _numbers(o, 3, f"world {name}: obstacles[{i}]", "[x, y, radius]")
        for i, o in enumerate(_items(d.get("obstacles", []), f"world {name}: obstacles"))
    ]
    for i, (_, _, r) in enumerate(obstacles):
        if r <= 0:
            raise GrlError(f"world {name}: obstacles[{i}] has a radius of {r:g}, not above 0")
    given = d.get("start", [size[0] / 2, size[1] / 2, 0.0])
    several = isinstance(given, list) and bool(given) and isinstance(given[0], list)
    poses = given if several else [given]
    starts = tuple(
        _numbers(
            pose,
            3,
            f"world {name}: start" + (f"[{i}]" if several else ""),
            "[x, y, heading]",
        )
        for i, pose in enumerate(poses)
    )
    for i, start in enumerate(starts):
        if not (0 < start[0] < size[0] and 0 < start[1] < size[1]):
            where = f"start[{i}]" if several else "start"
            raise GrlError(
                f"world {name}: {where} ({start[0]:g}, {start[1]:g}) is outside its "
                f"size {size[0]:g} x {size[1]:g}"
            )
    w, h = size
    for edge in ((0, 0, w, 0), (w, 0, w, h), (w, h, 0, h), (0, h, 0, 0)):
        if edge not in walls and (edge[2], edge[3], edge[0], edge[1]) not in walls:
            walls.append(edge)
    label = d.get("name", name)
    if not isinstance(label, str):
        raise GrlError(f"world {name}: name must be a string, not {label!r}")
    return World(
        label,
        size,
        np.array(walls, dtype=float).reshape(-1, 4),
        np.array(obstacles, dtype=float).reshape(-1, 3),
        starts[0],
        starts=starts,
    )


def _items(value: object, what: str) -> list:
    if not isinstance(value, list):
        raise GrlError(f"{what} must be a list, not {json.dumps(value)}")
    return value


def _numbers(value: object, n: int, what: str, shape: str) -> tuple:
    ok = (
        isinstance(value, list)
        and len(value) == n
        and all(type(v) in (int, float) and np.isfinite(v) for v in value)
    )
    if not ok or not isinstance(value, list):
        raise GrlError(f"{what} must be {n} finite numbers {shape}, not {json.dumps(value)}")
    return tuple(float(v) for v in value)


def load_world(spec: str) -> World:
    """A bundled world by name, or a JSON world file by path."""
    path = WORLDS_DIR / f"{spec}.json"
    if not path.exists():
        path = Path(spec)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError:
        names = ", ".join(sorted(p.stem for p in WORLDS_DIR.glob("*.json")))
        raise GrlError(
            f"no world {spec!r}: give a bundled world ({names}) or a JSON file"
        ) from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise GrlError(f"{path}:{e.lineno}:{e.colno}: world file is not JSON: {e.msg}") from None
    return world_from_dict(data, path.stem)


__all__ = ["World", "load_world", "world_from_dict"]
