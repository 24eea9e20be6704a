"""The picture of a simulated run: the world and the robot's path, and the traced
signals over time beneath it, on one shared time axis.

A matplotlib Figure made without pyplot, so a user's backend is left as it is (a
notebook's inline one) and nothing stays open. matplotlib (the `plot` extra) is
imported only when a picture is asked for.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from grl import GroupValue
from grl.errors import GrlError

DPI = 150
MAP_WIDTH = 7.0  # inches: the map's width; its height follows the world's aspect
TRACE_HEIGHT = 1.5
PALETTE = (
    "tab:blue",
    "tab:orange",
    "tab:green",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:olive",
    "tab:cyan",
    "tab:red",
    "tab:gray",
)


def figure(
    sim,
    traces: dict[str, list],
    times: Sequence[float],
    marks: dict[str, list[tuple[float, float]]] | None = None,
):
    """The Figure: `sim`'s world and path (None: traces only), then one panel per
    traced signal; `marks` are labelled points to draw on the map (waypoints, goals).

    Vectors and groups are drawn one line per element or field, labelled
    (`base.rotation`); booleans as steps between #f and #t; integers with whole ticks.
    """
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise GrlError("a picture needs matplotlib: pip install 'grl[plot]'") from None
    if sim is None and not traces:
        raise GrlError("nothing to draw: no simulated robot and no traced signals")
    map_height = 0.0
    if sim is not None:
        w, h = sim.world.size
        map_height = min(MAP_WIDTH * h / w, 9.0) + 0.8  # room for the title and labels
    fig = Figure(
        figsize=(MAP_WIDTH + 2.4, map_height + TRACE_HEIGHT * len(traces) + 0.4),
        layout="constrained",
        dpi=DPI,
    )
    ratios = ([map_height] if sim is not None else []) + [TRACE_HEIGHT] * len(traces)
    grid = fig.add_gridspec(len(ratios), 1, height_ratios=ratios)
    row = 0
    if sim is not None:
        _draw_map(fig.add_subplot(grid[0]), sim, marks or {})
        row = 1
    first = None
    for name, values in traces.items():
        ax = fig.add_subplot(grid[row], sharex=first)
        first = first or ax
        _draw_trace(ax, name, list(times), values)
        row += 1
    if first is not None:
        for ax in fig.axes[1 if sim is not None else 0 : -1]:
            ax.tick_params(labelbottom=False)
        fig.axes[-1].set_xlabel("time (s)")
    return fig


def save(fig, path: str) -> None:
    """Write the Figure as a PNG at the picture's resolution."""
    fig.savefig(path, dpi=DPI)


# --- the map ----------------------------------------------------------------------


def _draw_map(ax, sim, marks: dict) -> None:
    from matplotlib.patches import Circle

    world = sim.world
    for x1, y1, x2, y2 in world.walls:
        ax.plot([x1, x2], [y1, y2], color="black", linewidth=2, solid_capstyle="round")
    for x, y, r in world.obstacles:
        ax.add_patch(Circle((x, y), r, color="0.55"))
    drivers = sim.path_drivers
    names = [n for n in dict.fromkeys(drivers) if n]
    colour = {n: PALETTE[i % len(PALETTE)] for i, n in enumerate(names)}
    xs, ys = np.array([p[0] for p in sim.path]), np.array([p[1] for p in sim.path])
    start = 0
    for i in range(1, len(xs) + 1):  # one line per run of the same driver
        if i == len(xs) or drivers[i] != drivers[start]:
            stop = min(i + 1, len(xs))
            who = drivers[start]
            ax.plot(
                xs[start:stop],
                ys[start:stop],
                color=colour.get(who, "0.4"),
                linewidth=1.4,
                label=who if who else None,
            )
            start = i
    r = sim.robot.radius
    _robot(ax, sim.start_pose, r, "tab:green", "start")
    _robot(ax, (sim.robot.x, sim.robot.y, sim.robot.heading), r, "tab:red", "end")
    for j, (label, points) in enumerate(marks.items()):
        px, py = zip(*points) if points else ((), ())
        ax.plot(
            px,
            py,
            linestyle="none",
            marker="X",
            markersize=9,
            color=PALETTE[(len(names) + j) % len(PALETTE)],
            label=label,
        )
        for k, (x, y) in enumerate(points):
            if len(points) > 1:
                ax.annotate(str(k), (x, y), textcoords="offset points", xytext=(6, 6), fontsize=8)
    w, h = world.size
    pad = 0.03 * max(w, h)
    ax.set_xlim(-pad, w + pad)
    ax.set_ylim(-pad, h + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(
        f"{world.name}: {sim.robot.odometer / 1000:.1f} m driven, "
        f"{sim.robot.collisions} collision{'' if sim.robot.collisions == 1 else 's'}"
        f", {sim.cycles * sim.rt.dt:.0f} s"
    )
    handles, labels = ax.get_legend_handles_labels()
    # unique labels: a driver drawn in several runs appears once; a figure legend
    # "outside" is one the layout makes room for, beside the map, never on the walls
    seen = dict(zip(labels, handles))
    ax.figure.legend(
        seen.values(),
        seen.keys(),
        loc="outside right upper",
        frameon=False,
        title="path: driving the base",
    )


def _robot(ax, pose: tuple[float, float, float], radius: float, colour: str, label: str) -> None:
    from matplotlib.patches import Circle

    x, y, heading = pose
    ax.add_patch(
        Circle((x, y), radius, facecolor="none", edgecolor=colour, linewidth=1.6, zorder=4)
    )
    ax.plot(
        [x, x + radius * math.cos(heading)],
        [y, y + radius * math.sin(heading)],
        color=colour,
        linewidth=1.6,
        zorder=4,
    )
    ax.plot(
        [x], [y], marker="o", markersize=3, color=colour, linestyle="none", label=label, zorder=4
    )


# --- the traces ---------------------------------------------------------------------


def _draw_trace(ax, name: str, times: list[float], values: list) -> None:
    lines = _columns(name, values)
    if not lines:
        ax.text(
            0.5,
            0.5,
            f"{name}: no numeric value to draw",
            transform=ax.transAxes,
            ha="center",
            va="center",
            color="0.4",
        )
    booleans = all(_kind(vs) == "bool" for vs in lines.values())
    integers = all(_kind(vs) in ("int", "bool") for vs in lines.values())
    for label, vs in lines.items():
        ys = [float(v) if v is not None else math.nan for v in vs]
        if _kind(vs) == "bool":
            ax.step(times, ys, where="post", linewidth=1.2, label=label)
        else:
            ax.plot(times, ys, linewidth=1.2, label=label)
    if booleans:
        ax.set_yticks([0, 1], ["#f", "#t"])
        ax.set_ylim(-0.15, 1.15)
    elif integers:
        from matplotlib.ticker import MaxNLocator

        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylabel(name, rotation=0, ha="right", va="center")
    if len(lines) > 1:
        ax.legend(
            loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0, frameon=False, fontsize=8
        )
    ax.grid(True, linewidth=0.3, alpha=0.5)


def _columns(name: str, values: list) -> dict[str, list]:
    """One list of numbers (or bools) per line: a scalar is one line, a vector one per
    element (`name[3]`), a group one per field (`name.rotation`), nested groups too."""
    if not values:
        return {}
    first = values[0]
    if isinstance(first, GroupValue):
        out: dict[str, list] = {}
        for k, field in enumerate(first.fields):
            out.update(_columns(f"{name}.{field}", [v.values[k] for v in values]))
        return out
    if isinstance(first, np.ndarray):
        return {f"{name}[{k}]": [v[k].item() for v in values] for k in range(first.shape[0])}
    if isinstance(first, (bool, int, float, np.bool_, np.integer, np.floating)):
        return {name: [v.item() if isinstance(v, np.generic) else v for v in values]}
    return {}  # symbols: no line to draw


def _kind(values: list) -> str:
    if all(type(v) is bool for v in values):
        return "bool"
    if all(type(v) is int for v in values):
        return "int"
    return "float"
