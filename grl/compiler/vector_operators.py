"""The vector operators' entries (their inference and code): vector-max, -min,
-arg-max, -arg-min, -ref, -length, -min-region, -reduce, -region, -region-circular and
vector; `VECTOR_OPERATORS`, the entries, which operators.py adds to the table after the
scalar ones."""

from __future__ import annotations

from grl.errors import LinkError
from grl.signals.lifting import MAX_VECTOR_LENGTH

from .argtypes import ArgInfo, check_index, check_length, element, index, vector
from .operator_table import Code, Operator, inline, reducer

NUMPY_FOLDS = {"+": "__vsum", "*": "__vprod", "min": "__vmin", "max": "__vmax"}
"""The support function of a vector-reduce whose procedure is one of these primitives
(the procedure object itself, not another procedure of the same name): the same left
fold, computed by numpy (support.py)."""


def numpy_fold(fn: object) -> str | None:
    """The support function computing `(vector-reduce fn init v)`, or None: `fn` is
    then a procedure the fold calls for each element."""
    from grl.scheme.primitives import PRIMITIVES

    for name, support in NUMPY_FOLDS.items():
        if fn is PRIMITIVES.get(name):
            return support
    return None


def check_ref(op: str, v: ArgInfo, args: list[ArgInfo]) -> None:
    index(op, args[1], "index")
    check_index(op, v, args[1], 0)


def check_min_region(op: str, v: ArgInfo, args: list[ArgInfo]) -> None:
    index(op, args[1], "start")
    index(op, args[2], "length")
    if args[2].const == 0 and type(args[2].const) is int:
        raise LinkError(
            f"vector-min-region: an empty region (length 0) of {v.label} has no minimum"
        )
    check_length(op, v, args[2].const, args[2].label)
    check_index(op, v, args[1], args[2].const)


def infer_reduce(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
    vector(op, args[-1])  # the node holds (init, vector), its procedure aside
    if args[0].shape:
        raise LinkError(
            f"vector-reduce: the initial value {args[0].label} is a vector; a fold gives a scalar"
        )
    return "any", ()


def infer_region(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
    v, start, n = args
    vector(op, v)
    index(op, start, "start")
    if type(n.const) is not int or n.shape:
        raise LinkError(f"{op}: the length must be a constant integer >= 0, not {n.label}")
    check_length(op, v, n.const, n.label)
    if op == "vector-region":
        check_index(op, v, start, n.const)
    return v.vtype, (n.const,)


def infer_vector(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
    if len(args) > MAX_VECTOR_LENGTH:
        raise LinkError(
            f"vector: {len(args):,} elements are too many for a signal: a vector "
            f"signal holds at most {MAX_VECTOR_LENGTH:,}"
        )
    for a in args:
        if a.shape:
            raise LinkError(f"vector: the element {a.label} is itself a vector")
        if a.vtype == "symbol":
            raise LinkError(
                f"vector: the element {a.label} is a symbol (vectors hold numbers or booleans)"
            )
        element(op, a, "for a vector element")
    types = {a.vtype for a in args} - {"any"}
    if len(types) > 1:
        raise LinkError("vector: type clash: the elements mix " + " and ".join(sorted(types)))
    return (types.pop() if types else "number"), (len(args),)


def extreme_code(c: Code) -> str:
    (v,), (info,) = c.args, c.infos
    # .item() costs ~1 us on a numpy scalar; float() a tenth of that, but is only
    # right when the elements are known to be floats (an int vector stays exact)
    which = c.op[7:]
    reduce = f"{v}.{which}()"
    if info.nan_free:
        # Python's min over the elements as floats: a third of numpy's cost on short
        # vectors, and the same number unless it is a zero, whose sign numpy's
        # reduction may choose otherwise: then numpy's answer
        return f"(__x if (__x := {which}({v}.tolist())) != 0.0 else float({reduce}))"
    return f"float({reduce})" if info.floats else f"{reduce}.item()"


def ref_code(c: Code) -> str:
    v, i = c.args
    if type(c.infos[1].const) is int:  # a constant index was checked at link time
        return f"{v}.item({i})"
    return f"__vref({v}, {i})"


def region_code(c: Code) -> str:
    start, length = c.infos[1].const, c.infos[2].const
    if type(start) is int:  # constant start and length were checked at link time
        assert isinstance(length, int)
        return f"{c.args[0]}[{start}:{start + length}]"
    return f"__region({', '.join(c.args)})"


CIRCULAR_LIST = 32
"""The longest circular region taken by a list of its indices (longer: np.take)."""


def region_circular_code(c: Code) -> str:
    v, start, n = c.args
    first, length = c.infos[1].const, c.infos[2].const
    if type(first) is not int:  # a start signal: an exact integer or an error
        return f"__regc({v}, {start}, {n})"
    shape = c.infos[0].shape
    size = shape[0] if len(shape) == 1 and type(shape[0]) is int else 0
    if size > 0 and type(length) is int and 0 < length <= min(size, CIRCULAR_LIST):
        # the indices known at link time, wrapped as np.take's mode='wrap' wraps them:
        # a fifth of the cost of np.take of an arange (1.3 µs, more in a host's cycle)
        return f"{v}.take({[(first + i) % size for i in range(length)]})"
    return f"__np.take({v}, __np.arange({start}, {start} + {n}), mode='wrap')"


def min_region_code(c: Code) -> str:
    reduce = f"__region({', '.join(c.args)}, 1).min()"
    return f"float({reduce})" if c.infos[0].floats else f"{reduce}.item()"


def reduce_code(c: Code) -> str:
    fold = numpy_fold(c.fn)
    if fold is not None:
        return f"{fold}({c.args[0]}, {c.args[1]})"
    return f"__vreduce({c.fn_name}, {c.args[0]}, {c.args[1]})"


VECTOR_OPERATORS = [
    Operator("vector-max", (1, 1), reducer(None, nonempty=True), extreme_code),
    Operator("vector-min", (1, 1), reducer(None, nonempty=True), extreme_code),
    Operator(
        "vector-arg-max", (1, 1), reducer("number", nonempty=True), inline("int({0}.argmax())")
    ),
    Operator(
        "vector-arg-min", (1, 1), reducer("number", nonempty=True), inline("int({0}.argmin())")
    ),
    Operator("vector-ref", (2, 2), reducer(None, check=check_ref), ref_code),
    Operator("vector-length", (1, 1), reducer("number"), lambda c: str(c.infos[0].shape[0])),
    Operator("vector-min-region", (3, 3), reducer(None, check=check_min_region), min_region_code),
    Operator("vector-reduce", (2, 2), infer_reduce, reduce_code),  # (init, vector), its fn aside
    Operator("vector-region", (3, 3), infer_region, region_code),
    Operator("vector-region-circular", (3, 3), infer_region, region_circular_code),
    Operator("vector", (0, None), infer_vector, lambda c: f"__np.array([{', '.join(c.args)}])"),
]
"""The vector operators' entries, in the order they are added."""
