"""The standard procedures of R7RS-small chapter 6, written in Python.

Importing this package registers every one of them in `grl.scheme.primitives.PRIMITIVES`.
"""

from grl.scheme.lib import (  # noqa: F401  # imported for their registrations
    bytevectors,
    chars,
    complexes,
    files,
    lists,
    math_procedures,
    numbers,
    portio,
    ports,
    strings,
    symbols,
    system,
    vectors,
)
