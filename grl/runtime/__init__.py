"""The runtime: Runtime (load, step, run, inputs, outputs, tracing, redefinition)."""

from grl.runtime.history import Frame, History
from grl.runtime.runtime import Definition, Runtime, Trace
from grl.runtime.whatif import WhatIf
from grl.runtime.why import Arbitration

__all__ = ["Runtime", "Trace", "Definition", "History", "Frame", "WhatIf", "Arbitration"]
