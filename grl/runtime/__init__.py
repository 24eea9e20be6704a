"""The runtime: Runtime (load, step, run, inputs, outputs, tracing, redefinition)."""

from grl.runtime.runtime import Definition, Runtime, Trace

__all__ = ["Runtime", "Trace", "Definition"]
