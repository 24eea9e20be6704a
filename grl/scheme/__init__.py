"""The compile-time Scheme: an R7RS-small evaluator that compiles to closures.

`Interpreter` is the way in: `eval_string(text, source)`, `load(path)`,
`define(name, value)`, `lookup(name)`.
"""

from grl.scheme.interpreter import Environment, Interpreter

__all__ = ["Interpreter", "Environment"]
