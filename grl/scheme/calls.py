"""Calling a Scheme procedure from Python (for higher-order primitives).

Filled in by the evaluator: `call(proc, *args)` applies any Scheme procedure,
a closure or a Python primitive, and returns its value.
"""

from __future__ import annotations


def call(proc: object, *args: object) -> object:
    """Apply the Scheme procedure `proc` to `args` and return its result."""
    from grl.scheme.procedures import apply_procedure

    return apply_procedure(proc, args)
