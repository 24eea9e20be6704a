"""Scheme error objects and raised values.

An error object *is* a `SchemeError` whose `payload` is itself: `(error "msg" 1 2)`
makes one and raises it. Raising any other value (`(raise 42)`) raises a
`SchemeError` whose `payload` is that value, so a `guard` receives exactly what was
raised. `category` tells `read-error?` and `file-error?` apart.
"""

from __future__ import annotations

from typing import TypeGuard

from grl.errors import SchemeError
from grl.reader.printer import write_string


def error_object(
    message: str, irritants: tuple[object, ...] = (), category: str | None = None
) -> SchemeError:
    """A new error object (not yet raised)."""
    e = SchemeError(message, irritants=tuple(irritants), write=write_string)
    e.payload = e
    # grl.errors.SchemeError does not declare the attributes this layer adds to it:
    # category (read-error?, file-error?), continuable, and dynamic.signaled's
    e.category = category  # type: ignore[attr-defined]
    return e


def raised_value(obj: object, continuable: bool = False) -> SchemeError:
    """The Python exception that carries a raised Scheme value `obj`."""
    if isinstance(obj, SchemeError):
        return obj
    e = SchemeError(f"uncaught exception: {write_string(obj)}", payload=obj)
    e.category = None  # type: ignore[attr-defined]
    e.continuable = continuable  # type: ignore[attr-defined]
    return e


def is_error_object(obj: object) -> TypeGuard[SchemeError]:
    return isinstance(obj, SchemeError)
