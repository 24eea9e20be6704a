"""Text to Scheme data: the Lark grammar, datum types with source spans, the printer.

`read_all(text, source)` reads every datum of a text; `read_located(text, source)`
also gives each top-level datum's span. Errors are `GrlSyntaxError`, or
`IncompleteInput` when the text merely ends too early.
"""

from grl.reader.datum import (
    EOF,
    NIL,
    UNSPECIFIED,
    Char,
    EmptyList,
    MString,
    Pair,
    Symbol,
    equal,
    eqv,
    is_true,
    list_to_python,
    make_list,
    sym,
)
from grl.reader.printer import display_string, write_string
from grl.reader.reader import read_all, read_first, read_located, read_source
from grl.source import Span, register_source, source_line

__all__ = [
    "EOF",
    "NIL",
    "UNSPECIFIED",
    "Char",
    "EmptyList",
    "MString",
    "Pair",
    "Symbol",
    "equal",
    "eqv",
    "is_true",
    "list_to_python",
    "make_list",
    "sym",
    "display_string",
    "write_string",
    "read_all",
    "read_first",
    "read_located",
    "read_source",
    "Span",
    "register_source",
    "source_line",
]
