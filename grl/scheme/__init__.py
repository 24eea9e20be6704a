"""The compile-time Scheme: an R7RS-small evaluator that compiles to closures.

`Interpreter` is the way in: `eval_string(text, source)`, `load(path)`,
`define(name, value)`, `lookup(name)`. `(exit)` raises `SchemeExit` (not an error),
which a host catches to stop.
"""

from grl.scheme.interpreter import Environment, Interpreter
from grl.scheme.lib.system import SchemeExit

__all__ = ["Interpreter", "Environment", "SchemeExit"]
