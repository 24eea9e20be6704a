"""What `grl sim` writes besides its summary: the picture, and recorded inputs.

The picture needs matplotlib (the `plot` extra), imported only when asked for. The
recording is CSV with a header `cycle,time,INPUT,...` and values in Scheme syntax,
which `grl run FILE --inputs REC.csv` replays.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence

from grl.errors import GrlError
from grl.reader.printer import write_string


def plot(path: str, sim, traces: dict[str, list], times: list[float]) -> None:
    """Write the picture of `figure` to the PNG file `path`."""
    figure(sim, traces, times).savefig(path, dpi=90)


def figure(sim, traces: dict[str, list], times: list[float]):
    """The world, the robot's path and, beneath, the traced signals over time.

    A matplotlib Figure made without pyplot, so the user's backend is left as it
    is (a notebook's inline one, say) and nothing is kept open. `sim` may be None:
    then only the traces are drawn.
    """
    try:
        from matplotlib.figure import Figure
        from matplotlib.patches import Circle
    except ImportError:
        raise GrlError("a plot needs matplotlib: pip install 'grl[plot]'") from None
    maps = 1 if sim is not None else 0
    if not maps and not traces:
        raise GrlError("nothing to plot: no simulated robot and no traced signals")
    rows = maps + len(traces)
    fig = Figure(figsize=(7, 7 * maps + 1.6 * len(traces) + (1 - maps)), layout="tight")
    grid = fig.add_gridspec(rows, 1, height_ratios=[5] * maps + [1] * len(traces))
    if sim is not None:
        ax = fig.add_subplot(grid[0])
        w = sim.world
        for x1, y1, x2, y2 in w.walls:
            ax.plot([x1, x2], [y1, y2], color="black", linewidth=2)
        for x, y, r in w.obstacles:
            ax.add_patch(Circle((x, y), r, color="gray"))
        xs, ys = zip(*sim.path)
        ax.plot(xs, ys, color="tab:blue", linewidth=1)
        ax.plot(xs[0], ys[0], "go", label="start")
        ax.plot(xs[-1], ys[-1], "ro", label="end")
        ax.set_aspect("equal")
        ax.set_title(f"{w.name}: {sim.robot.odometer:.0f} mm, "
                     f"{sim.robot.collisions} collisions")
        ax.legend(loc="upper right")
    for i, (name, values) in enumerate(traces.items()):
        tax = fig.add_subplot(grid[maps + i])
        tax.plot(times, [_number(v) for v in values], linewidth=1)
        tax.set_ylabel(name)
    if traces:
        tax.set_xlabel("time (s)")
    return fig


def _number(v: object) -> float:
    if v is True or v is False:
        return float(v)
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


class Recorder:
    """Writes the inputs a program was given, one CSV row per cycle."""

    def __init__(self, path: str, names: Sequence[str]) -> None:
        try:
            self.file = open(path, "w", newline="", encoding="utf-8")  # noqa: SIM115
        except OSError as e:
            raise GrlError(f"cannot write {path}: {e.strerror}") from None
        self.writer = csv.writer(self.file)
        self.writer.writerow(["cycle", "time", *names])

    def record(self, cycle: int, time: float, values: dict) -> None:
        self.writer.writerow([cycle, repr(round(time, 9)),
                              *(write_string(v) for v in values.values())])

    def close(self) -> None:
        self.file.close()


def read_inputs(path: str) -> tuple[list[str], list[list[object]], list[float]]:
    """A recording: the input names, per cycle their values, and the times."""
    from grl.reader import read_all

    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise GrlError(f"cannot read {path}: {e.strerror}") from None
    if not rows or rows[0][:2] != ["cycle", "time"]:
        raise GrlError(f"{path}:1:1: not a recording: the header must start cycle,time")
    names = rows[0][2:]
    out = []
    times = []
    for i, row in enumerate(rows[1:], start=2):
        if len(row) != len(rows[0]):
            raise GrlError(f"{path}:{i}:1: {len(row)} fields, the header has {len(rows[0])}")
        values = []
        for text in row[2:]:
            data = read_all(text, f"{path}:{i}")
            if len(data) != 1:
                raise GrlError(f"{path}:{i}: {text!r} is not one value")
            values.append(data[0])
        out.append(values)
        try:
            times.append(float(row[1]))
        except ValueError:
            raise GrlError(f"{path}:{i}: the time {row[1]!r} is not a number") from None
    return names, out, times
