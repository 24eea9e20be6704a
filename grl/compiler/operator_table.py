"""The run-time operators' table (operators.py describes an entry): the entries
(`Operator`), what an entry's code is written from (`Code`), adding and removing one,
the look-ups the linker and the generator make (`arity`, `infer`, `code`), and what
the entries share (`numeric`, `reducer`: two kinds of inference; `inline`, `test`,
`arms`, `truth`: pieces of code)."""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

from grl.errors import LinkError
from grl.table import Table

from .argtypes import ArgInfo, broadcast, number, vector

NUMBERS = ("float", "int")


class Code(NamedTuple):
    """What an entry's `code` is given: the node's operator, its arguments' expressions
    and what is known of them, the shape of its result, its procedure (`fn`) and the
    name the code calls it by (`fn_name`)."""

    op: str
    args: list[str]
    infos: list[ArgInfo]
    shape: tuple
    fn_name: str
    fn: object

    @property
    def vec(self) -> bool:
        """Whether the result or an argument is a vector."""
        return bool(self.shape) or any(i.shape for i in self.infos)

    def call(self) -> str:
        """The primitive called every cycle: element-wise over vectors, with Python
        scalars (the result array gets a plain dtype)."""
        if self.vec and self.op != "call":
            return f"__vmap({self.fn_name}, {', '.join(self.args)})"
        return f"{self.fn_name}({', '.join(self.args)})"


class Operator(NamedTuple):
    """One run-time operator: its name, node arity, type inference, code and (for one
    that is not a Scheme primitive yet) the Python function computing it."""

    name: str
    arity: tuple[int, int | None] | None
    infer: Callable[[str, list[ArgInfo]], tuple[str, tuple]]
    code: Callable[[Code], str | None] | None = None
    compute: Callable | None = None


_make_code = tuple.__new__


def _adding(op: Operator) -> None:
    """With `compute`, make `op` the Scheme procedure `op.name` of the interpreters made
    from now on, lifting onto signals (a primitive of that name is refused)."""
    from grl.scheme.primitives import PRIMITIVES, runtime_primitive

    if op.compute is not None:
        if op.name in PRIMITIVES:
            raise ValueError(f"{op.name} is already a Scheme procedure")
        if op.arity is None:
            raise ValueError(f"run-time operator {op.name}: its compute needs an arity")
        lo, hi = op.arity
        # any_type: a signal among the arguments is looked for before `compute` sees them
        runtime_primitive(op.name, lo, hi, any_type=True)(op.compute)


def _removed(op: Operator) -> None:
    """Take away the Scheme procedure `_adding` made (another primitive is then called
    every cycle, as any)."""
    from grl.scheme.primitives import PRIMITIVES

    if op.compute is not None:
        PRIMITIVES.pop(op.name, None)


TABLE = Table[Operator]("run-time operator", on_add=_adding, on_remove=_removed)
"""The run-time operators (grl/table.py): `add(op)` refuses a name already there and,
with `compute`, makes it a Scheme procedure (`_adding`); `remove(name)` takes it and that
procedure out; `with added(op): ...` is the table with `op`, as it was after."""

OPERATORS: dict[str, Operator] = TABLE.entries
"""The run-time operators by name, in the order they were added."""

add = TABLE.add
remove = TABLE.remove
added = TABLE.added


def arity(op: str) -> tuple[int, int | None]:
    """(fewest, most) arguments of operator `op` as a network node; most None: any."""
    entry = OPERATORS.get(op)
    if entry is not None and entry.arity is not None:
        return entry.arity
    from grl.scheme.primitives import PRIMITIVES

    prim = PRIMITIVES.get(op)
    return getattr(prim, "arity", (0, None))


def _check_count(op: str, args: list[ArgInfo]) -> None:
    lo, hi = arity(op)
    n = len(args)
    if n < lo or (hi is not None and n > hi):
        want = f"exactly {lo}" if lo == hi else f"at least {lo}" if hi is None else f"{lo} to {hi}"
        raise LinkError(f"{op}: wrong number of arguments: expected {want}, got {n}")


def infer(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
    """(vtype, shape) of `op` applied to `args`; a LinkError for a wrong number or
    kind of arguments (never another exception: this is where user mistakes end)."""
    _check_count(op, args)
    entry = OPERATORS.get(op)
    if entry is None:
        return "any", ()
    return entry.infer(op, args)


def code(
    op: str,
    args: list[str],
    infos: list[ArgInfo],
    shape: tuple,
    fn_name: str,
    fn: object = None,
) -> str:
    """The Python expression for `op` applied to argument expressions `args` (`fn`: the
    node's procedure, `fn_name` what the code calls it)."""
    c = _make_code(Code, (op, args, infos, shape, fn_name, fn))  # (NamedTuple's __new__, faster)
    entry = OPERATORS.get(op)
    out = entry.code(c) if entry is not None and entry.code is not None else None
    return c.call() if out is None else out


def test(expr: str, info: ArgInfo) -> str:
    """A scalar test by Scheme's rule (only #f is false): a plain truth test when the
    test is certainly a boolean."""
    return expr if info.certain == "bool" else f"{expr} is not False"


def arms(args: list[str], infos: list[ArgInfo], shape: tuple) -> list[str]:
    """The two arms of a choice by a scalar test: a scalar arm of a vector choice is
    made a vector of the choice's shape."""
    return [a if not shape or i.shape else f"__np.full({shape}, {a})" for a, i in zip(args, infos)]


def truth(expr: str, info: ArgInfo) -> str:
    """A vector test as numpy booleans, by Scheme's rule: only #f is false."""
    if info.vtype == "bool":
        return expr
    return f"__np.ones({info.shape}, dtype=bool)"


def numeric(result: str, integers: bool = False) -> Callable:
    """The inference of an element-wise operator over numbers, giving `result`
    ("number" or "bool"); `integers`: a constant such as 0.5 or +nan.0 is refused."""

    def infer_numeric(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
        for a in args:
            number(op, a)
            if integers and type(a.const) is float and not a.const.is_integer():
                raise LinkError(f"{op}: expected an integer, but {a.label} is not one")
        return result, broadcast(op, args)

    return infer_numeric


def reducer(result: str | None, nonempty: bool = False, check: Callable | None = None):
    """The inference of an operator giving a scalar of a vector (its first argument):
    `result` the type, None for the type of the vector's elements (an element of a
    vector of booleans is a boolean); `nonempty`: an empty vector is refused; `check`:
    the operator's own checks of its other arguments, given (op, vector, args)."""

    def infer_reducer(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
        v = args[0]
        vector(op, v, nonempty=nonempty)
        if check is not None:
            check(op, v, args)
        return (v.vtype if result is None else result), ()

    return infer_reducer


def inline(template: str) -> Callable[[Code], str]:
    """The code of a one-argument operator written the same over scalars and vectors:
    `template` with {0} its argument."""
    return lambda c: template.format(*c.args)
