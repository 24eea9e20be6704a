"""A picture of two runs of one program's outputs over time: what happened and what
another program (or the same one again) made of the same inputs (`,whatif`, `grl
replay --plot`). Each number of each output is a row; needs matplotlib."""

from __future__ import annotations

import math
from collections.abc import Sequence

from grl import GrlError, GroupValue

Series = dict[str, tuple[list[float | None], list[float | None]]]


def series(
    names: Sequence[str], first: dict[str, list[object]], second: dict[str, list[object]]
) -> Series:
    """Both runs' numbers of each output, by label; a part only the first run's output
    has is a gap in the second's line."""
    out: Series = {}
    for name in names:
        was, now = numbers(name, first[name]), numbers(name, second[name])
        gaps: list[float | None] = [None] * len(second[name])
        out.update({label: (was[label], now.get(label, gaps)) for label in was})
    return out


def numbers(name: str, values: Sequence[object]) -> dict[str, list[float | None]]:
    """Each numeric part of an output over time, by label (`base rotation`): a group's
    number fields (a GroupValue, or a recording's JSON object), or the output itself if
    it is a number; None where a cycle has no such number."""
    first = next((v for v in values if v is not None), None)
    fields = _fields(first)
    if fields is not None:
        parts = [_fields(v) for v in values]
        return {
            f"{name} {f}": [_number(p.get(f)) if p is not None else None for p in parts]
            for f, x in fields.items()
            if _number(x) is not None
        }
    if _number(first) is not None:
        return {name: [_number(v) for v in values]}
    return {}


def _fields(v: object) -> dict[str, object] | None:
    """A group's fields by name, as a value or as a recording's JSON holds it."""
    if isinstance(v, GroupValue):
        return dict(zip(v.fields, v.values))
    return v if isinstance(v, dict) else None


def _gaps(values: list[float | None]) -> list[float]:
    """A line's values, None (no value that cycle) as NaN: a gap in the line."""
    return [math.nan if v is None else v for v in values]


def _number(v: object) -> float | None:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def two_runs(
    times: Sequence[float],
    lines: Series,
    names: tuple[str, str] = ("what happened", "what if"),
):  # -> matplotlib.figure.Figure
    """The figure: one row per label, both runs' lines over `times`."""
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise GrlError("a picture needs matplotlib: pip install 'grl[plot]'") from None
    if not lines:
        raise GrlError("no output holds a number to draw")
    fig = Figure(figsize=(7, 1.2 + 1.6 * len(lines)), layout="constrained")
    for i, (label, (first, second)) in enumerate(lines.items()):
        ax = fig.add_subplot(len(lines), 1, i + 1)
        ax.plot(times, _gaps(first), label=names[0])
        ax.plot(times, _gaps(second), label=names[1], linestyle="--")
        ax.set_ylabel(label)
        if i == 0:
            ax.legend(loc="upper right")
    fig.axes[-1].set_xlabel("time (s)")
    return fig
