"""Recorded inputs as CSV: `grl sim --record REC.csv` writes them, `grl run FILE
--inputs REC.csv` replays them. The header is `cycle,time,INPUT,...` and the values
are in Scheme syntax. (The picture is grl/sim/picture.py.)
"""

from __future__ import annotations

import csv
from collections.abc import Sequence

from grl.errors import GrlError
from grl.reader import write_string


class Recorder:
    """Writes the inputs a program was given, one CSV row per cycle."""

    def __init__(self, path: str, names: Sequence[str]) -> None:
        try:
            self.file = open(path, "w", newline="", encoding="utf-8")
        except OSError as e:
            raise GrlError(f"cannot write {path}: {e.strerror}") from None
        self.writer = csv.writer(self.file)
        self.writer.writerow(["cycle", "time", *names])
        self.rows = 0  # cycles recorded

    def record(self, cycle: int, time: float, values: dict) -> None:
        self.writer.writerow(
            [cycle, repr(round(time, 9)), *(write_string(v) for v in values.values())]
        )
        self.rows += 1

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
