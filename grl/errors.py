"""The error classes of grl.

One root, `GrlError`, for the mistakes in a program (located, one sentence, the line
and a caret); a bug in grl itself is any other Python exception, a traceback.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from grl.source import Span, caret_excerpt


class GrlError(Exception):
    """Root of every error grl raises on purpose."""

    def __init__(self, message: str, span: Span | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.span = span

    def located(self, span: Span | None) -> GrlError:
        """Give the error a location if it has none yet; returns self."""
        if self.span is None:
            self.span = span
        return self

    def details(self) -> list[str]:
        """Extra lines printed after the excerpt (subclasses add backtraces, loops)."""
        return []

    def format(self) -> str:
        """The full message: `file:line:col: kind: sentence`, the line and a caret."""
        where = f"{self.span}: " if self.span is not None else ""
        parts = [f"{where}{self.kind()}: {self.sentence()}"]
        excerpt = caret_excerpt(self.span)
        if excerpt:
            parts.append(excerpt)
        parts.extend(self.details())
        return "\n".join(parts)

    def kind(self) -> str:
        return "error"

    def sentence(self) -> str:
        """The one-sentence description, without location."""
        return self.message

    def __str__(self) -> str:
        return self.format()


class GrlSyntaxError(GrlError):
    """Text that is not valid GRL/Scheme lexical syntax."""

    def kind(self) -> str:
        return "syntax error"


class IncompleteInput(GrlSyntaxError):
    """Text that ends too early: an open list, string or block comment.

    A REPL catches this to ask for another line.
    """


class SchemeError(GrlError):
    """A Scheme condition that reached the host: an error object or a raised value.

    `payload` is the raised Scheme object (an error object for `error` and for
    errors the interpreter detects); `backtrace` lists Scheme frames, innermost
    first, as (procedure name, span) pairs. `write` prints an irritant: the Scheme
    layer hands in its printer (this module stands below the reader).
    """

    def __init__(
        self,
        message: str,
        span: Span | None = None,
        irritants: tuple[object, ...] = (),
        payload: object = None,
        write: Callable[[object], str] = repr,
    ) -> None:
        super().__init__(message, span)
        self.irritants = irritants
        self.payload = payload
        self.write = write
        self.backtrace: list[tuple[str, Span | None]] = []

    def sentence(self) -> str:
        if not self.irritants:
            return self.message
        return " ".join([self.message, *(self.write(x) for x in self.irritants)])

    def details(self) -> list[str]:
        if not self.backtrace:
            return []
        lines = ["backtrace (innermost first):"]
        runs: list[list[Any]] = []  # consecutive identical frames are shown once, counted
        for frame in self.backtrace:
            if runs and runs[-1][0] == frame:
                runs[-1][1] += 1
            else:
                runs.append([frame, 1])
        for (name, span), count in runs[:12]:
            where = f" at {span}" if span is not None else ""
            lines.append(f"  in {name}{where}" + (f" ({count} times)" if count > 1 else ""))
        if len(runs) > 12:
            lines.append(f"  ... {len(runs) - 12} more")
        return lines


class LinkError(GrlError):
    """A signal network that cannot be linked (undefined signal, type clash, ...).

    `definition` names the global definition whose linking failed, where known."""

    definition: str | None = None

    def kind(self) -> str:
        return "link error"


class CycleError(LinkError):
    """A combinational loop or a recursive plan; names the members of the cycle."""


class RunError(GrlError):
    """A cycle that failed: names the signal (and its source) whose computation raised.

    Nothing of the failed cycle is committed."""

    def kind(self) -> str:
        return "run-time error"


class MotorFault(RunError):
    """A cycle whose motor command (an output a host drives with) is not finite.

    Raised like any failed cycle: nothing of it is committed. A host that moves a
    robot answers it with a zero command (SPEC §10.1); `output` names the output."""

    def __init__(self, message: str, span: Span | None = None, output: str = "") -> None:
        super().__init__(message, span)
        self.output = output


class CallbackError(GrlError):
    """A host callback (`on_output`) raised; the cycle it was handed stays committed."""

    def __init__(self, message: str, span: Span | None = None, output: str = "") -> None:
        super().__init__(message, span)
        self.output = output

    def kind(self) -> str:
        return "host callback error"


class ProgramExit(GrlError):
    """The program called `(exit N)` or `(emergency-exit N)`; `status` is the exit status."""

    def __init__(self, status: int, emergency: bool = False) -> None:
        super().__init__(f"the program exited with status {status}")
        self.status = status
        self.emergency = emergency

    def kind(self) -> str:
        return "exit"


class InputError(GrlError):
    """A host-supplied input of the wrong name, type or shape; the cycle is not run."""

    def kind(self) -> str:
        return "input error"


class FallbackWarning(UserWarning):
    """`Runtime(backend="c")`: a program the C back end refuses runs on the Python back
    end, all of it (docs/c-backend.md). A warning, not an error: the program runs; a
    host that must not fall back makes it one (`warnings.simplefilter("error", ...)`)."""
