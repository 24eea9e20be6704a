"""grl: GRL, the Generic Robot Language, hosted in Python.

The embedding API: `Runtime` runs a GRL program cycle by cycle; the errors are the
classes of grl.errors. `Runtime` is imported on first use, so that `import
grl.reader` stays light (no numpy).
"""

from typing import TYPE_CHECKING

from grl.errors import (
    CycleError,
    FallbackWarning,
    GrlError,
    GrlSyntaxError,
    IncompleteInput,
    InputError,
    LinkError,
    MotorFault,
    ProgramExit,
    RunError,
    SchemeError,
)

if TYPE_CHECKING:  # what __getattr__ hands out, as the type checker should see it
    from grl.runtime import Arbitration, Definition, History, Runtime, Trace, WhatIf
    from grl.runtime.check import check_program
    from grl.signals.signal import GroupValue, Signal

try:
    from importlib.metadata import version as _version

    __version__ = _version("grl")
except Exception:  # run from a source tree that was never installed
    __version__ = "0+unknown"

__all__ = [
    "__version__",
    "Runtime",
    "Trace",
    "History",
    "WhatIf",
    "Arbitration",
    "Definition",
    "GroupValue",
    "Signal",
    "check_program",
    "GrlError",
    "GrlSyntaxError",
    "IncompleteInput",
    "SchemeError",
    "LinkError",
    "CycleError",
    "RunError",
    "InputError",
    "MotorFault",
    "ProgramExit",
    "FallbackWarning",
]


def _language() -> None:
    """The behavior library, actions and plans: the runtime cannot import them (it
    stands below them, DESIGN.md), so they register as libraries of forms when
    imported (grl/signals/library.py), and the face imports them before handing out
    anything that makes a Runtime. Here rather than in the runtime's package so that
    grl.runtime keeps to its layer, and lazily so that `import grl.reader` stays light."""
    import grl.plans  # noqa: F401  (imports grl.behaviors first)


def __getattr__(name: str) -> object:
    if name in ("Runtime", "Trace", "History", "WhatIf", "Arbitration"):
        _language()
        from grl import runtime

        return getattr(runtime, name)
    if name == "load_ipython_extension":  # %load_ext grl: the %%grl cell magic
        from grl.kernel import load_ipython_extension

        return load_ipython_extension
    if name == "check_program":
        _language()
        from grl.runtime.check import check_program

        return check_program
    if name == "Definition":
        _language()
        from grl.runtime import Definition

        return Definition
    if name in ("GroupValue", "Signal"):
        from grl.signals import signal

        return getattr(signal, name)
    raise AttributeError(f"module 'grl' has no attribute {name!r}")
