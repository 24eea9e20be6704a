"""Multiple return values (`values`, `call-with-values`)."""

from __future__ import annotations


class MultipleValues:
    """Zero or more than one value returned at once; one value is just the value."""

    __slots__ = ("items",)

    def __init__(self, items: tuple[object, ...]) -> None:
        self.items = items

    def scheme_repr(self) -> str:
        from grl.reader.printer import write_string

        return " ".join(write_string(x) for x in self.items)


def values(*xs: object) -> object:
    """The Scheme `values`: one value is returned as itself."""
    if len(xs) == 1:
        return xs[0]
    return MultipleValues(xs)


def as_tuple(value: object) -> tuple[object, ...]:
    """The values of `v` as a tuple (one value: a 1-tuple)."""
    if type(value) is MultipleValues:
        return value.items
    return (value,)
