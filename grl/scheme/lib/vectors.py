"""R7RS vectors (6.8). A vector is a Python `list`.

`vector-map` and `vector-for-each` call procedures and belong to the evaluator; the
run-time vector operations of SPEC §5 (`vector-max`, ...) belong to the signal layer.
"""

from __future__ import annotations

from grl.reader.datum import UNSPECIFIED, make_list
from grl.scheme.lib.args import destination, index, length_arg, span
from grl.scheme.lib.lists import elements
from grl.scheme.primitives import primitive, wrong_type


def vector_arg(proc: str, v: object, position: int | None = 1) -> list[object]:
    """`v`, which must be a vector."""
    if type(v) is not list:
        raise wrong_type(proc, "a vector", v, position)
    return v


@primitive("vector?", 1)
def is_vector(x: object) -> bool:
    return type(x) is list


@primitive("make-vector", 1, 2)
def make_vector(k: object, fill: object = False) -> list[object]:
    return [fill] * length_arg("make-vector", k, 1)


@primitive("vector", 0, None)
def vector(*items: object) -> list[object]:
    return list(items)


@primitive("vector-length", 1)
def vector_length(v: object) -> int:
    return len(vector_arg("vector-length", v, None))


@primitive("vector-ref", 2)
def vector_ref(v: object, k: object) -> object:
    vec = vector_arg("vector-ref", v)
    return vec[index("vector-ref", k, len(vec), "vector")]


@primitive("vector-set!", 3)
def vector_set(v: object, k: object, x: object) -> object:
    vec = vector_arg("vector-set!", v)
    vec[index("vector-set!", k, len(vec), "vector")] = x
    return UNSPECIFIED


def _slice(proc: str, v: object, start: object, end: object, position: int = 1) -> list[object]:
    vec = vector_arg(proc, v, position)
    i, j = span(proc, len(vec), "vector", start, end, position + 1)
    return vec[i:j]


@primitive("vector->list", 1, 3)
def vector_to_list(v: object, start: object = None, end: object = None) -> object:
    return make_list(_slice("vector->list", v, start, end))


@primitive("list->vector", 1)
def list_to_vector(lst: object) -> list[object]:
    return elements("list->vector", lst)


@primitive("vector-copy", 1, 3)
def vector_copy(v: object, start: object = None, end: object = None) -> list[object]:
    return _slice("vector-copy", v, start, end)


@primitive("vector-copy!", 3, 5)
def vector_copy_into(
    to: object, at: object, source: object, start: object = None, end: object = None
) -> object:
    target = vector_arg("vector-copy!", to)
    piece = _slice("vector-copy!", source, start, end, position=3)  # a copy: overlap is safe
    k = destination("vector-copy!", at, len(target), len(piece))
    target[k : k + len(piece)] = piece
    return UNSPECIFIED


@primitive("vector-fill!", 2, 4)
def vector_fill(v: object, fill: object, start: object = None, end: object = None) -> object:
    vec = vector_arg("vector-fill!", v)
    i, j = span("vector-fill!", len(vec), "vector", start, end, position=3)
    vec[i:j] = [fill] * (j - i)
    return UNSPECIFIED


@primitive("vector-append", 0, None)
def vector_append(*vectors: object) -> list[object]:
    out: list[object] = []
    for i, v in enumerate(vectors, 1):
        out.extend(vector_arg("vector-append", v, i))
    return out
