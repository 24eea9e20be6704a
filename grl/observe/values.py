"""A signal's value as JSON, the JSON schema of its type, and back (for replay).

numbers are JSON numbers (an exact integer stays an integer, ±inf is written 1e999 and
-1e999, which every JSON reader takes as ±infinity, NaN is null), booleans are booleans,
symbols are strings, vectors are arrays, groups are objects with their field names. A
value JSON cannot hold exactly (an exact fraction, a complex number) is a string of
its Scheme text.

A recording encodes every value of every cycle, so `value_encoder` makes each
channel's messages with orjson where it is installed (the `observe` extra; some ten
times faster than Python's float formatting), and checks its output: a non-finite
number (which orjson writes as null) or a value orjson does not take goes through
`to_json`, which builds the text directly.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from importlib import import_module
from types import ModuleType
from typing import Any

import numpy as np

from grl.reader import Symbol, write_string


def _optional(module: str) -> ModuleType | None:
    try:
        return import_module(module)
    except ImportError:
        return None


orjson = _optional("orjson")  # the recording works without it, more slowly


def to_json(v: Any) -> str:
    """The JSON text of a value (any a signal holds: told apart by type, fast)."""
    t = type(v)
    if t is float:
        return repr(v) if v - v == 0.0 else _nonfinite(v)
    if t is bool:
        return "true" if v else "false"
    if t is int:
        return str(v)
    if t is np.ndarray:
        return _array(v)
    if t is Symbol:
        return json.dumps(v.name)
    if t is dict:  # a group as value_encoder's plain form gives it
        return "{" + ",".join(f"{json.dumps(f)}:{to_json(p)}" for f, p in v.items()) + "}"
    if t is list or t is tuple:  # a vector as a recording reads it (observer.py)
        return "[" + ",".join(map(to_json, v)) + "]"
    fields = getattr(v, "fields", None)
    if fields is not None:  # a group
        return "{" + ",".join(f'"{f}":{to_json(p)}' for f, p in zip(fields, v.values)) + "}"
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return to_json(float(v))
    return json.dumps(write_string(v))


def _nonfinite(v: float) -> str:
    return "null" if v != v else "1e999" if v > 0 else "-1e999"


def _array(a: np.ndarray) -> str:
    if a.dtype.kind == "f":
        if np.isfinite(a).all():
            return json.dumps(a.tolist())
        return (
            "["
            + ",".join(
                _array(x) if a.ndim > 1 else to_json(x) for x in (a if a.ndim > 1 else a.tolist())
            )
            + "]"
        )
    if a.dtype.kind == "b":
        return json.dumps(a.tolist())
    return json.dumps(a.tolist(), default=write_string)


def value_encoder(schema: dict) -> Callable[[int, float, object], bytes]:
    """The messages `{"cycle", "time", "value"}` of a value channel whose JSON schema is
    `schema`, from the value as the Observer's `Runtime.sampler` reads it (a group: the
    tuple of its fields' values; a vector: a tuple or list, nested for a matrix)."""
    body = value_body(schema)
    return lambda cycle, t, v: message_head(cycle, t) + body(v) + b"}"


def message_head(cycle: int, t: float) -> bytes:
    """What every value message of a cycle starts with (a recording makes it once)."""
    return b'{"cycle":%d,"time":%b,"value":' % (cycle, repr(round(t, 9)).encode())


def value_body(schema: dict) -> Callable[[object], bytes]:
    """The JSON of a value of this schema (see value_encoder)."""
    plain = _plain(schema["properties"]["value"])

    def slow(v: Any) -> bytes:
        return to_json(plain(v) if plain is not None else v).encode()

    if orjson is None:
        return slow
    dumps, option = orjson.dumps, orjson.OPT_SERIALIZE_NUMPY

    def fast(v: Any) -> bytes:
        try:
            out = dumps(plain(v) if plain is not None else v, default=_default, option=option)
        except TypeError:  # an integer beyond 64 bits, a vector orjson does not take
            return slow(v)
        return out if b"null" not in out else slow(v)  # ±inf is 1e999, not null

    return fast


def _default(v: object) -> object:
    """What orjson writes for a value it does not know: a symbol's name, or the Scheme
    text (a rational, a complex number)."""
    if type(v) is Symbol:
        return v.name
    if isinstance(v, (np.bool_, np.integer, np.floating)):
        return v.item()
    return write_string(v)


def _plain(schema: dict) -> Callable[[tuple], dict] | None:
    """A group's tuple of field values as a dict of its fields (None: not a group)."""
    if schema.get("type") != "object":
        return None
    fields = schema["required"]
    inner = [_plain(schema["properties"][f]) for f in fields]
    if not any(inner):
        return lambda v: dict(zip(fields, v))
    return lambda v: {f: p if g is None else g(p) for f, g, p in zip(fields, inner, v)}


def schema_of(v: Any) -> dict:
    """The JSON schema of a value's type (what Foxglove shows and plots)."""
    t = type(v)
    if t is bool or isinstance(v, np.bool_):
        return {"type": "boolean"}
    if t is int or isinstance(v, np.integer):
        return {"type": "integer"}
    if t is float or isinstance(v, np.floating):
        return {"type": "number"}
    if t is Symbol:
        return {"type": "string"}
    if t is np.ndarray:
        item: dict = schema_of(v.dtype.type(0)) if v.dtype.kind in "biuf" else {}
        for n in reversed(v.shape):
            item = {"type": "array", "items": item, "minItems": n, "maxItems": n}
        return item
    fields = getattr(v, "fields", None)
    if fields is not None:
        return {
            "type": "object",
            "title": v.type_name,
            "properties": {f: schema_of(p) for f, p in zip(fields, v.values)},
            "required": list(fields),
        }
    return {"type": "string"}  # its Scheme text


def type_name(v: Any) -> str:
    """A short name of a value's type, for a schema's title: number, 16-vector, rt-vector."""
    if type(v) is np.ndarray:
        return "×".join(map(str, v.shape)) + "-vector"
    fields = getattr(v, "fields", None)
    if fields is not None:
        return v.type_name
    s = schema_of(v)["type"]
    return "symbol" if type(v) is Symbol else s
