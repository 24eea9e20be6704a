"""What a host gets back from the runtime as data: a `Definition` for each definition
of the running program (`Runtime.definitions()`), a `Trace` of some signals cycle by
cycle (`Runtime.trace()`)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, NamedTuple

from grl.errors import GrlError
from grl.source import Span

if TYPE_CHECKING:
    from .runtime import Runtime


class Definition(NamedTuple):
    """One definition of the running program, as `Runtime.definitions()` lists it."""

    name: str
    role: str
    type: str
    shape: tuple[Any, ...]
    span: Span | None  # where it is defined (None: made by the host, not by source)
    default: object = None  # an input's default value (what it reads until fed)


class Trace:
    """Per-cycle values of some signals: rows of (cycle, time, value, ...)."""

    def __init__(self, names: list[str]) -> None:
        self.names = names
        self.rows: list[tuple[Any, ...]] = []

    def record(self, rt: Runtime) -> None:
        """Add the row of the cycle that just ran."""
        self.rows.append((rt.cycle - 1, rt.time, *(rt.value(n) for n in self.names)))

    def column(self, name: str) -> list[Any]:
        i = self.names.index(name) + 2
        return [r[i] for r in self.rows]

    def to_frame(self) -> Any:  # a pandas DataFrame (pandas is optional)
        """The rows as a pandas DataFrame indexed by cycle: a `time` column, then one
        per signal (a vector or group value stays one object per cell)."""
        try:
            import pandas as pd  # type: ignore[import-untyped]
        except ImportError:
            raise GrlError("Trace.to_frame needs pandas: pip install pandas") from None
        frame = pd.DataFrame(self.rows, columns=["cycle", "time", *self.names])
        return frame.set_index("cycle")
