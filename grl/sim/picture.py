"""The picture of a simulated run: the world and the robot's path, and the traced
signals over time beneath it, on one shared time axis.

A matplotlib Figure made without pyplot, so a user's backend is left as it is (a
notebook's inline one) and nothing stays open. matplotlib (the `plot` extra) is
imported only when a picture is asked for.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from grl import GroupValue
from grl.errors import GrlError

DPI = 150
MAP_WIDTH = 7.0  # inches: the map's width; its height follows the world's aspect
TRACE_HEIGHT = 1.5
LEGEND_WIDTH = 2.6  # inches: the legend column beside the panels
PALETTE = (
    "tab:blue",
    "tab:orange",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:olive",
    "tab:cyan",
    "tab:gray",
    "tab:green",
    "tab:red",
)
"""The colours of who drove the base, green and red last: they are the start and end."""

MARK_COLOURS = ("black", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan")
"""Marks' colours: black first, never the start's green or the end's red."""


def figure(
    sim,
    traces: dict[str, list],
    times: Sequence[float],
    marks: dict[str, list[tuple[float, float]]] | None = None,
    units: Callable[[str], str] | None = None,
):
    """The Figure: `sim`'s world and path (None: traces only), then one panel per
    traced signal; `marks` are labelled points to draw on the map (waypoints, goals);
    `units(line)` is the unit of a drawn line ("" if none is known).

    Vectors and groups are drawn one line per element or field, labelled
    (`base.rotation`); booleans as steps between #f and #t; integers with whole ticks.
    The path is coloured by who drove the base, with arrows coloured by time (laps
    that overlap told apart); the same stretches are shaded on the traces.
    """
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise GrlError("a picture needs matplotlib: pip install 'grl[plot]'") from None
    if sim is None and not traces:
        raise GrlError("nothing to draw: no simulated robot and no traced signals")
    fig, grid = _canvas(Figure, sim, len(traces))
    row = 0
    colours = _driver_colours(sim) if sim is not None else {}
    if sim is not None:
        _draw_map(
            fig.add_subplot(grid[0, 0], label="map"),
            _side(fig, grid[0, 1]),
            sim,
            marks or {},
            colours,
            shaded=bool(traces),
        )
        row = 1
    _draw_traces(fig, grid, row, sim, traces, times, colours, units or (lambda line: ""))
    return fig


def _canvas(figure_class, sim, traces: int):
    """The Figure and its grid: the map's row (if there is a `sim`), one row per trace,
    and a column of its own for the legends, so a long one narrows no panel."""
    map_height = 0.0
    if sim is not None:
        w, h = sim.world.size
        map_height = min(MAP_WIDTH * h / w, 9.0) + 0.9  # room for the title and labels
    fig = figure_class(
        figsize=(MAP_WIDTH + LEGEND_WIDTH + 1.4, map_height + TRACE_HEIGHT * traces + 0.4),
        layout="constrained",
        dpi=DPI,
    )
    ratios = ([map_height] if sim is not None else []) + [TRACE_HEIGHT] * traces
    grid = fig.add_gridspec(
        len(ratios), 2, height_ratios=ratios, width_ratios=[MAP_WIDTH, LEGEND_WIDTH]
    )
    return fig, grid


def _draw_traces(fig, grid, row: int, sim, traces: dict, times, colours: dict, units) -> None:
    """One panel per traced signal from grid row `row` on, sharing the time axis."""
    panels: list = []
    for name, values in traces.items():
        ax = fig.add_subplot(
            grid[row, 0], sharex=panels[0] if panels else None, label=f"trace {name}"
        )
        panels.append(ax)
        _draw_trace(ax, name, list(times), values, units)
        if len(ax.get_lines()) > 1:
            _side(fig, grid[row, 1]).legend(
                *ax.get_legend_handles_labels(), loc="center left", frameon=False, fontsize=8
            )
        if sim is not None and times:
            _shade_drivers(ax, sim, colours, times[-1] + sim.rt.dt)
        row += 1
    if panels:
        for ax in panels[:-1]:
            ax.tick_params(labelbottom=False)
        panels[-1].set_xlabel("time (s)")


def panels(fig) -> tuple:
    """The map (None if there is none) and the trace panels of a `figure`, in order."""
    axes = {ax.get_label(): ax for ax in fig.axes}
    traces = [ax for label, ax in axes.items() if label.startswith("trace ")]
    return axes.get("map"), traces


def _side(fig, cell):
    """An empty cell of the legend column."""
    ax = fig.add_subplot(cell, label="legend")
    ax.axis("off")
    return ax


def save(fig, path: str) -> None:
    """Write the Figure as a PNG at the picture's resolution."""
    fig.savefig(path, dpi=DPI)


# --- the map ----------------------------------------------------------------------


def _driver_colours(sim) -> dict[str, str]:
    """A colour per behavior that drove the base, in the order they first did."""
    names = [n for n in dict.fromkeys([d for _, d in sim.drives] + sim.path_drivers) if n]
    return {n: PALETTE[i % len(PALETTE)] for i, n in enumerate(names)}


def _draw_map(ax, side, sim, marks: dict, colour: dict[str, str], shaded: bool) -> None:
    from matplotlib.patches import Circle

    world = sim.world
    for x1, y1, x2, y2 in world.walls:
        ax.plot([x1, x2], [y1, y2], color="black", linewidth=2, solid_capstyle="round")
    for x, y, r in world.obstacles:
        ax.add_patch(Circle((x, y), r, color="0.55"))
    xs, ys = np.array([p[0] for p in sim.path]), np.array([p[1] for p in sim.path])
    _draw_path(ax, xs, ys, sim.path_drivers, colour)
    arrows = _arrows(ax, xs, ys, np.array(sim.path_times()), 0.028 * max(world.size))
    r = sim.robot.radius
    _robot(ax, sim.start_pose, r, "tab:green", "start")
    _robot(ax, (sim.robot.x, sim.robot.y, sim.robot.heading), r, "tab:red", "end")
    _draw_marks(ax, marks)
    _frame(ax, world.size, marks)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(
        f"{world.name}: {sim.robot.odometer / 1000:.1f} m driven, "
        f"{sim.robot.collisions} collision{'' if sim.robot.collisions == 1 else 's'}"
        f", {sim.cycles * sim.rt.dt:.0f} s"
    )
    _map_legend(ax, side, arrows, shaded)


ARROWS = 24  # direction arrows along a path, at most


def _draw_path(ax, xs, ys, drivers: list, colour: dict[str, str]) -> None:
    """The path, one line per run of the same driver, in its colour."""
    start = 0
    for i in range(1, len(xs) + 1):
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


def _draw_marks(ax, marks: dict) -> None:
    """Each mark's points (waypoints, goals), numbered where it has several."""
    for j, (label, points) in enumerate(marks.items()):
        px, py = zip(*points) if points else ((), ())
        ax.plot(
            px,
            py,
            linestyle="none",
            marker="X",
            markersize=9,
            color=MARK_COLOURS[j % len(MARK_COLOURS)],
            label=label,
            zorder=5,  # a target is drawn over the path and the robot that reached it
        )
        for k, (x, y) in enumerate(points):
            if len(points) > 1:
                ax.annotate(str(k), (x, y), textcoords="offset points", xytext=(6, 6), fontsize=8)


def _frame(ax, size: tuple[float, float], marks: dict) -> None:
    """The map's limits: the world, and every mark even off it (graded's goal in the arena,
    a waypoint past a wall): a target the picture cuts off is the one it was asked to show."""
    w, h = size
    points = [(x, y) for ps in marks.values() for x, y in ps if np.isfinite(x) and np.isfinite(y)]
    x0, x1 = min([0.0, *(x for x, _ in points)]), max([w, *(x for x, _ in points)])
    y0, y1 = min([0.0, *(y for _, y in points)]), max([h, *(y for _, y in points)])
    pad = 0.03 * max(x1 - x0, y1 - y0)
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(y0 - pad, y1 + pad)


def _map_legend(ax, side, arrows, shaded: bool) -> None:
    """Who drove the base, in the legend column beside the map, and the arrows' time."""
    handles, labels = ax.get_legend_handles_labels()
    # unique labels: a driver drawn in several runs appears once; never on the walls
    seen = dict(zip(labels, handles))
    side.legend(
        seen.values(),
        seen.keys(),
        loc="upper left",
        frameon=False,
        title="driving the base\n(the path; shaded\non the traces)"
        if shaded
        else "driving the base",
        alignment="left",
    )
    if arrows is not None:  # the arrows' time scale, under the legend
        bar = ax.figure.colorbar(arrows, cax=side.inset_axes([0.04, 0.04, 0.07, 0.4]))
        bar.set_label("arrows: time (s)")


def _arrows(ax, xs: np.ndarray, ys: np.ndarray, ts: np.ndarray, size: float):
    """Arrows along the path, evenly spaced by distance, pointing the way the robot went
    and coloured by when (a colour bar in seconds): a second lap over the first shows
    in other colours, and which way each went. `size` is an arrow's length in mm. The
    arrows (a matplotlib Quiver), or None on a path too short for one."""
    if len(xs) < 2:
        return None
    steps = np.hypot(np.diff(xs), np.diff(ys))
    along = np.concatenate([[0.0], np.cumsum(steps)])
    if along[-1] <= 0:
        return None
    spacing = max(along[-1] / ARROWS, 150.0)
    at = np.searchsorted(along, np.arange(spacing / 2, along[-1], spacing))
    at = at[(at > 0) & (at < len(xs))]
    dx, dy = xs[at] - xs[at - 1], ys[at] - ys[at - 1]
    length = np.hypot(dx, dy)
    keep = length > 0
    at, dx, dy, length = at[keep], dx[keep], dy[keep], length[keep]
    if not len(at):
        return None
    arrows = ax.quiver(
        xs[at],
        ys[at],
        dx / length * size,
        dy / length * size,
        ts[at],
        cmap="viridis",
        angles="xy",
        scale_units="xy",
        scale=1,
        width=0.006,
        pivot="mid",
        zorder=3,
    )
    # the colours span the arrows' own times: a run that ends standing still still
    # gets the whole scale for the part where it moved
    arrows.set_clim(float(ts[at[0]]), max(float(ts[at[-1]]), float(ts[at[0]]) + 1e-9))
    return arrows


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


def _shade_drivers(ax, sim, colour: dict[str, str], end: float) -> None:
    """The stretches each behavior drove the base, shaded in its colour on a trace: one
    collection per behavior (a long run has many stretches), full height, behind the
    lines; labelled with the behavior's name."""
    drives = sim.drives
    stretches: dict[str, list[tuple[float, float]]] = {}
    for k, (start, who) in enumerate(drives):
        stop = drives[k + 1][0] if k + 1 < len(drives) else end
        if who and stop > start:
            stretches.setdefault(who, []).append((start, stop - start))
    for who, spans in stretches.items():
        ax.broken_barh(
            spans,
            (0.0, 1.0),
            transform=ax.get_xaxis_transform(),
            facecolors=colour.get(who, "0.8"),
            alpha=0.12,
            linewidth=0,
            antialiased=False,  # no pale seam where two stretches meet
            zorder=0,
            label=f"_{who} drove the base",  # (a leading _: kept out of the legends)
        )


def _draw_trace(ax, name: str, times: list[float], values: list, units: Callable) -> None:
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
    unit = {label: "" if _kind(vs) == "bool" else units(label) for label, vs in lines.items()}
    shared = set(unit.values())
    one = shared.pop() if len(shared) == 1 else None  # the axis's unit, if one for all
    for label, vs in lines.items():
        ys = [float(v) if v is not None else math.nan for v in vs]
        text = label if one is not None or not unit[label] else f"{label} ({unit[label]})"
        if _kind(vs) == "bool":
            ax.step(times, ys, where="post", linewidth=1.2, label=text)
        else:
            ax.plot(times, ys, linewidth=1.2, label=text)
    if booleans:
        ax.set_yticks([0, 1], ["#f", "#t"])
        ax.set_ylim(-0.15, 1.15)
    elif integers:
        from matplotlib.ticker import MaxNLocator

        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylabel(f"{name}\n({one})" if one else name, rotation=0, ha="right", va="center")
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
