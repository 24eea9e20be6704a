"""Record types of `define-record-type`: the type, its instances and procedures."""

from __future__ import annotations

from collections.abc import Callable

from grl.reader.datum import UNSPECIFIED
from grl.scheme.primitives import fail, named, wrong_type


class RecordType:
    """A record type: a name and field names."""

    __slots__ = ("name", "fields")

    def __init__(self, name: str, fields: list[str]) -> None:
        self.name = name
        self.fields = fields

    def scheme_repr(self) -> str:
        return f"#<record-type {self.name}>"

    def constructor(self, name: str, fields: list[str]) -> Callable[..., object]:
        index = [self.fields.index(f) for f in fields]
        n = len(self.fields)

        def construct(*args: object) -> Record:
            if len(args) != len(index):
                raise fail(
                    f"{name}: wrong number of arguments: expected exactly "
                    f"{len(index)}, got {len(args)}"
                )
            values: list[object] = [False] * n
            for i, v in zip(index, args):
                values[i] = v
            return Record(self, values)

        return named(construct, name, len(index), len(index))

    def predicate(self, name: str) -> Callable[..., object]:
        def is_record(x: object) -> bool:
            return type(x) is Record and x.rtype is self

        return named(is_record, name, 1, 1)

    def accessor(self, name: str, field: str) -> Callable[..., object]:
        i = self.fields.index(field)
        what = f"a {self.name.strip('<>')} record"

        def access(record: object) -> object:
            if type(record) is not Record or record.rtype is not self:
                raise wrong_type(name, what, record)
            return record.values[i]

        return named(access, name, 1, 1)

    def modifier(self, name: str, field: str) -> Callable[..., object]:
        i = self.fields.index(field)
        what = f"a {self.name.strip('<>')} record"

        def modify(record: object, value: object) -> object:
            if type(record) is not Record or record.rtype is not self:
                raise wrong_type(name, what, record)
            record.values[i] = value
            return UNSPECIFIED

        return named(modify, name, 2, 2)


class Record:
    """An instance of a record type."""

    __slots__ = ("rtype", "values")

    def __init__(self, rtype: RecordType, values: list[object]) -> None:
        self.rtype = rtype
        self.values = values

    def scheme_repr(self) -> str:
        from grl.reader.printer import write_string

        fields = " ".join(f"{f}={write_string(v)}" for f, v in zip(self.rtype.fields, self.values))
        return f"#<{self.rtype.name.strip('<>')}{' ' if fields else ''}{fields}>"


def make_record_type(name: str, fields: list[str]) -> RecordType:
    return RecordType(name, fields)
