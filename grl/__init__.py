"""grl: GRL, the Generic Robot Language, hosted in Python.

The embedding API: `Runtime` runs a GRL program cycle by cycle; the errors are the
classes of grl.errors.
"""

from grl.errors import (
    CycleError,
    GrlError,
    GrlSyntaxError,
    IncompleteInput,
    InputError,
    LinkError,
    RunError,
    SchemeError,
)
from grl.runtime import Runtime, Trace

__all__ = ["Runtime", "Trace", "GrlError", "GrlSyntaxError", "IncompleteInput", "SchemeError",
           "LinkError", "CycleError", "RunError", "InputError"]
