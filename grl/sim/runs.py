"""A picture of two runs of one program's outputs over time: what happened and what
another program (or the same one again) made of the same inputs (`,whatif`, `grl
replay --plot`). Each number of each output is a row; needs matplotlib."""

from __future__ import annotations

import math
from collections.abc import Sequence

from grl import GrlError, GroupValue


def numbers(name: str, values: Sequence[object]) -> dict[str, list[float | None]]:
    """Each numeric part of an output over time, by label (`base rotation`): a group's
    number fields, or the output itself if it is a number."""
    first = values[0] if values else None
    if isinstance(first, GroupValue):
        return {
            f"{name} {f}": [_number(v[f]) if isinstance(v, GroupValue) else None for v in values]
            for f in first.fields
            if _number(first[f]) is not None
        }
    if _number(first) is not None:
        return {name: [_number(v) for v in values]}
    return {}


def _gaps(values: list[float | None]) -> list[float]:
    """A line's values, None (no value that cycle) as NaN: a gap in the line."""
    return [math.nan if v is None else v for v in values]


def _number(v: object) -> float | None:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def two_runs(
    times: Sequence[float],
    series: dict[str, tuple[list[float | None], list[float | None]]],
    names: tuple[str, str] = ("what happened", "what if"),
):  # -> matplotlib.figure.Figure
    """The figure: one row per label, both runs' lines over `times`."""
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise GrlError("a picture needs matplotlib: pip install 'grl[plot]'") from None
    if not series:
        raise GrlError("no output holds a number to draw")
    fig = Figure(figsize=(7, 1.2 + 1.6 * len(series)), layout="constrained")
    for i, (label, (first, second)) in enumerate(series.items()):
        ax = fig.add_subplot(len(series), 1, i + 1)
        ax.plot(times, _gaps(first), label=names[0])
        ax.plot(times, _gaps(second), label=names[1], linestyle="--")
        ax.set_ylabel(label)
        if i == 0:
            ax.legend(loc="upper right")
    fig.axes[-1].set_xlabel("time (s)")
    return fig
