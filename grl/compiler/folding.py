"""Which nodes of a linked network fold into their one reader's line instead of a line
of their own: a single-use temporary becomes part of its reader's expression.

A node folds when it is unnamed (every named signal keeps its line: a host may read it
with `rt.value`), read once, not read by a state element or a plan (they read it every
cycle), cannot fail (so the error location of a failing cycle, which comes from the
line, stays right), and its reader writes each argument once (`(a + b)`, not
`(b if b < a else a)`). Folded into an arm of a signal `if`, a computation is done only
in the cycles that take that arm: the conditional expression evaluates one arm.
"""

from __future__ import annotations

from .network import Network, Node, flatten

NUMBERS = ("float", "int")
SAFE_READERS = {"+", "-", "*", "/", "<", ">", "<=", ">=", "=", "not", "if", "abs"}
"""Operators whose code writes each argument once (scalar forms)."""
MAX_DEPTH = 6
"""Folds nest at most this deep: a line stays readable and far from the parser's limit."""


def folds(net: Network) -> set[int]:
    """The ids of the nodes that fold into their one reader's line."""
    roots: set[int] = {id(n) for n in flatten(net.cells.values())}
    roots.update(id(n) for n in net.extra_roots)
    count: dict[int, int] = {}
    reader: dict[int, Node] = {}
    for n in net.nodes:
        if n.kind == "state":  # what a state element reads is read every cycle
            roots.add(id(n))
            roots.update(id(a) for a in n.args)
        for a in n.args:
            count[id(a)] = count.get(id(a), 0) + 1
            reader[id(a)] = n
    out: set[int] = set()
    depth: dict[int, int] = {}
    for n in net.nodes:  # in order: what a node reads is decided before it
        if id(n) in roots or count.get(id(n)) != 1 or not _cannot_fail(n):
            continue
        r = reader[id(n)]
        if r.kind != "op" or r.op not in SAFE_READERS or r.shape or any(a.shape for a in r.args):
            continue
        d = 1 + max((depth.get(id(a), 0) for a in n.args), default=0)
        if d <= MAX_DEPTH:
            depth[id(n)] = d
            out.add(id(n))
    return out


def _cannot_fail(n: Node) -> bool:
    """Whether computing `n` (a scalar op) cannot raise: the plain forms over numbers of
    known exactness, a boolean negation, a choice, and element reads checked when
    linking (a constant index, a reduction of a nonempty vector of floats)."""
    if n.kind != "op" or n.shape:
        return False
    op, args = n.op, n.args
    if op in ("vector-ref", "vector-max", "vector-min"):
        v = args[0]
        if op == "vector-ref":
            i = args[1]
            return i.kind == "const" and type(i.value) is int and not i.shape
        return v.certain == "float"
    if any(a.shape for a in args):
        return False
    kinds = [a.certain for a in args]
    if op in ("not", "if"):
        return True
    if op in ("<", ">", "<=", ">=", "="):
        return all(k in NUMBERS for k in kinds)
    if op in ("+", "-", "*", "min", "max", "clamp", "abs"):
        # exact with exact, or floats with floats and small exact constants: never
        # an exact integer too large for a float
        return bool(args) and (all(k == "int" for k in kinds) or all(map(_floaty, args)))
    if op == "/" and len(args) == 2:
        b = args[1]
        return _floaty(args[0]) and b.kind == "const" and type(b.value) is float and b.value != 0
    return False


def _floaty(a: Node) -> bool:
    """A float, or an exact constant that converts to one exactly."""
    if a.certain == "float":
        return True
    return a.kind == "const" and type(a.value) is int and abs(a.value) <= 2**53
