"""The C statements computing each node of the network: the same IEEE operations, in
the same order, as the Python step function's (grl/compiler/generate.py and the
operators' table), written for C's types (types.py). A statement that can fail (an
integer division by zero, a vector index out of range) records the failure in `err`
and the cycle commits nothing (language.md §6, as in Python)."""

from __future__ import annotations

import math
from collections.abc import Callable

from grl.compiler.network import Node

from .types import CType, literal, refuse

MATH = {
    "sqrt": "sqrt",
    "exp": "exp",
    "log": "log",
    "sin": "sin",
    "cos": "cos",
    "tan": "tan",
    "asin": "asin",
    "acos": "acos",
    "floor": "floor",
    "ceiling": "ceil",
    "truncate": "trunc",
}
COMPLEX = {
    "sqrt": "the square root of a negative number",
    "log": "the logarithm of a negative number",
    "asin": "the arcsine of a number beyond -1 to 1",
    "acos": "the arccosine of a number beyond -1 to 1",
}
"""The scalar functions whose result is complex outside a domain: an error in a cycle,
as Python's step function raises (language.md §5: signals carry real numbers)."""
COMPARE = {"=": "==", "<": "<", ">": ">", "<=": "<=", ">=": ">="}
CHECKED = {"+": "grl_iadd", "-": "grl_isub", "*": "grl_imul"}
"""The integer operations as C helpers that fail the cycle beyond 64 bits (prelude.py)."""


class Nodes:
    """The C code of nodes: `ref(n)` what a reader writes for n's value, `lines(n)` the
    statements declaring and computing n; `fail(n, message)` an error's number."""

    def __init__(
        self,
        types: dict[int, CType],
        single: bool,
        fail: Callable[[Node, str], int],
        state_field: Callable[[Node, int], str],
        input_field: Callable[[Node], str],
    ) -> None:
        self.types = types
        self.single = single
        self.fail = fail
        self.state_field = state_field  # (state node, sub-slot) → its state struct field
        self.input_field = input_field  # an input node → its inputs struct field
        self.consts: list[str] = []  # file-scope constant vectors
        self._const_names: set[str] = set()  # theirs

    # --- types and names ---------------------------------------------------------------

    def ctype(self, t: CType) -> str:
        return {"bool": "bool", "int": "int64_t", "real": "grl_real"}[t.kind]

    def t(self, n: Node) -> CType:
        return self.types[id(n)]

    def overflow(self, n: Node) -> int:
        """The error of an integer result beyond 64 bits (Python's integers grow)."""
        return self.fail(n, f"{n.op}: an integer beyond the 64 bits C holds")

    def fn(self, name: str) -> str:
        """A <math.h> function for the real type (its float variant under --float)."""
        return f"{name}f" if self.single else name

    def lit(self, v: object, kind: str) -> str:
        return literal(v, kind, self.single)

    def ref(self, n: Node) -> str:
        if n.kind == "const":
            t = self.t(n)
            if t.shape:
                name = f"k{n.order}"
                if name not in self._const_names:
                    self._const_names.add(name)
                    values = n.value.tolist()  # type: ignore[attr-defined]
                    items = ", ".join(self.lit(x, t.kind) for x in values)
                    self.consts.append(f"static const {self.ctype(t)} {name}[{t.n}] = {{{items}}};")
                return name
            return self.lit(n.value, t.kind)
        if n.kind == "clock":
            return {"time": "time", "dt": "dt", "cycle": "cycle"}[n.op]
        return f"s{n.order}"

    def conv(self, expr: str, have: CType, want: str) -> str:
        """`expr` of type `have` as a `want` (an integer or a boolean made a real)."""
        if want == "real" and have.kind != "real":
            return f"(grl_real){expr}"
        return expr

    def at(self, n: Node, i: str) -> str:
        """Element `i` of n's value (n itself when it is a scalar: broadcast)."""
        return f"{self.ref(n)}[{i}]" if self.t(n).shape else self.ref(n)

    def truth(self, n: Node, i: str = "") -> str:
        """Whether n's value (element i) is true: a number always is."""
        t = self.t(n)
        if t.kind != "bool":
            return "true"
        return self.at(n, i) if i else self.ref(n)

    # --- statements --------------------------------------------------------------------

    def lines(self, n: Node) -> list[str]:
        """The statements computing n (none for a constant or a clock)."""
        if n.kind in ("const", "clock"):
            self.ref(n)
            return []
        t, local = self.t(n), self.ref(n)
        ct = self.ctype(t)
        if n.kind == "input":
            if t.shape:
                return [f"const {ct} *{local} = in->{self.input_field(n)};"]
            return [f"const {ct} {local} = in->{self.input_field(n)};"]
        if n.kind == "state":
            return self._state(n, t, ct, local)
        if n.op in ("vector-region", "vector-region-circular"):
            return self._region(n, t, ct, local)
        if n.op == "vector" and t.shape:
            items = ", ".join(self.conv(self.ref(a), self.t(a), t.kind) for a in n.args)
            return [f"{ct} {local}[{t.n}] = {{{items}}};"]
        if n.op in ("vector-max", "vector-min", "vector-min-region", "vector-reduce"):
            return self._fold(n, t, ct, local)
        if n.op in ("vector-arg-max", "vector-arg-min"):  # numpy's: the first, a NaN first
            v = n.args[0]
            which = "most" if n.op == "vector-arg-max" else "least"
            fn = f"grl_arg{which}_{self.t(v).kind[0]}"
            return [f"{ct} {local} = {fn}({self.ref(v)}, {self.t(v).n});"]
        if t.shape:  # element-wise
            return [
                f"{ct} {local}[{t.n}];",
                f"for (int i = 0; i < {t.n}; i++) {local}[i] = {self.scalar(n, 'i')};",
            ]
        return [f"{ct} {local} = {self.scalar(n, '')};"]

    def scalar(self, n: Node, i: str) -> str:
        """The expression of n's value (of its element i, element-wise ops)."""
        op, t = n.op, self.t(n)
        args = n.args
        ts = [self.t(a) for a in args]
        xs = [self.at(a, i) if i else self.ref(a) for a in args]
        kind = t.kind
        if op in ("+", "*", "-"):
            if kind == "real":
                xs = [self.conv(x, a, "real") for x, a in zip(xs, ts)]
            elif kind == "int":  # beyond 64 bits fails the cycle: C would wrap (or worse)
                e = self.overflow(n)
                if len(xs) == 1:
                    return f"grl_ineg({xs[0]}, &err, {e})" if op == "-" else xs[0]
                out = xs[0]
                for x in xs[1:]:
                    out = f"{CHECKED[op]}({out}, {x}, &err, {e})"
                return out
            if op == "-" and len(xs) == 1:
                return f"(-{xs[0]})"
            return "(" + f" {op} ".join(xs) + ")"
        if op == "/":
            return self._divide(n, xs, ts)
        if op in ("quotient", "remainder", "modulo"):
            e = self.fail(n, f"{op}: division by zero")
            fn = {"quotient": "grl_quotient", "remainder": "grl_remainder", "modulo": "grl_modulo"}
            if op == "quotient":  # (quotient INT64_MIN -1) is beyond 64 bits
                return f"grl_quotient({xs[0]}, {xs[1]}, &err, {e}, {self.overflow(n)})"
            return f"{fn[op]}({xs[0]}, {xs[1]}, &err, {e})"
        if op == "abs":
            if kind == "real":
                return f"{self.fn('fabs')}({xs[0]})"
            return f"grl_iabs({xs[0]}, &err, {self.overflow(n)})"
        if op == "square":
            return f"({xs[0]} * {xs[0]})"
        if op in ("min", "max"):
            xs = [self.conv(x, a, kind) for x, a in zip(xs, ts)]
            return self._extreme(op, xs, kind, vector=bool(i))
        if op == "clamp":
            xs = [self.conv(x, a, kind) for x, a in zip(xs, ts)]
            return f"grl_clamp_{kind[0]}({', '.join(xs)})"
        if op in ("floor", "ceiling", "round", "truncate"):
            if kind == "int":
                return xs[0]
            return f"grl_round({xs[0]})" if op == "round" else f"{self.fn(MATH[op])}({xs[0]})"
        if op in ("sqrt", "exp", "log", "sin", "cos", "tan", "asin", "acos", "atan"):
            xs = [self.conv(x, a, "real") for x, a in zip(xs, ts)]
            if op == "atan" and len(xs) == 2:
                return f"{self.fn('atan2')}({xs[0]}, {xs[1]})"
            if len(xs) != 1:
                raise refuse(n, f"({op} ...) of {len(xs)} arguments")
            if op in COMPLEX and not i:  # a complex result fails the cycle, as in Python
                e = self.fail(n, f"{op}: {COMPLEX[op]} is a complex number")
                return f"grl_{op}_real({xs[0]}, &err, {e})"
            return f"{self.fn(MATH.get(op, op))}({xs[0]})"
        if op == "expt":
            if kind == "int":
                return f"grl_ipow({xs[0]}, {xs[1]}, &err, {self.overflow(n)})"
            xs = [self.conv(x, a, "real") for x, a in zip(xs, ts)]
            if not i:
                e = self.fail(
                    n, "expt: a negative number to a fractional power is a complex number"
                )
                return f"grl_expt_real({xs[0]}, {xs[1]}, &err, {e})"
            return f"{self.fn('pow')}({xs[0]}, {xs[1]})"
        if op in ("exact",):
            return xs[0]
        if op == "inexact":
            return self.conv(xs[0], ts[0], "real")
        if op in COMPARE:
            if len(xs) < 2:  # (< x) holds
                return "true"
            if len({a.kind for a in ts}) > 1:
                xs = [self.conv(x, a, "real") for x, a in zip(xs, ts)]
            exact = all(a.kind != "real" for a in ts)
            pairs = [
                # an integer compared with itself: what it gives (clang's -Werror refuses
                # the tautology; a real is not equal to itself when it is NaN)
                ("true" if op in ("=", "<=", ">=") else "false")
                if exact and a == b
                else f"{a} {COMPARE[op]} {b}"
                for a, b in zip(xs, xs[1:])
            ]
            return "(" + " && ".join(pairs) + ")"
        if op in ("zero?", "positive?", "negative?"):
            return f"({xs[0]} {({'zero?': '==', 'positive?': '>', 'negative?': '<'})[op]} 0)"
        if op in ("even?", "odd?"):
            return f"({xs[0]} % 2 {'==' if op == 'even?' else '!='} 0)"
        if op == "not":
            return f"(!{xs[0]})" if ts[0].kind == "bool" else "false"
        if op in ("eq?", "eqv?", "equal?"):
            if ts[0].kind != ts[1].kind or ts[0].kind == "real":
                raise refuse(n, f"({op} ...) of reals or of values of two types")
            return "true" if xs[0] == xs[1] else f"({xs[0]} == {xs[1]})"  # as = of itself
        if op == "if":
            test = self.truth(args[0], i if ts[0].shape else "")
            a, b = (self.conv(x, at, kind) for x, at in zip(xs[1:], ts[1:]))
            return f"({test} ? {a} : {b})"
        if op == "vector-ref":
            return self._ref(n, xs, ts)
        if op == "vector-length":
            return str(ts[0].n)
        raise refuse(n, f"the operator {op}")

    def _divide(self, n: Node, xs: list[str], ts: list[CType]) -> str:
        if len(xs) != 2 and not all(a.kind == "real" for a in ts):
            raise refuse(n, "(/ ...) of other than two numbers, not all reals")
        if len(xs) == 2 and ts[0].kind == "int" and ts[1].kind == "int":
            e = self.fail(n, "/: division by zero")
            return f"grl_divide({xs[0]}, {xs[1]}, &err, {e})"
        xs = [self.conv(x, a, "real") for x, a in zip(xs, ts)]
        if len(xs) == 1:
            return f"({self.lit(1.0, 'real')} / {xs[0]})"
        return "(" + " / ".join(xs) + ")"

    def _extreme(self, op: str, xs: list[str], kind: str, vector: bool) -> str:
        """min/max: Python's builtin rule over scalars (the first unless a later one is
        less), numpy's over vectors (a NaN wins)."""
        if vector and kind == "real":
            out = xs[0]
            for x in xs[1:]:
                out = f"grl_v{op}({out}, {x})"
            return out
        out = xs[0]
        for x in xs[1:]:
            out = f"grl_{op}_{kind[0]}({out}, {x})"
        return out

    def _ref(self, n: Node, xs: list[str], ts: list[CType]) -> str:
        v, i = xs
        index = n.args[1]
        if index.kind == "const":  # checked at link time
            return f"{v}[{i}]"
        e = self.fail(n, f"vector-ref: index out of range for a vector of {ts[0].n}")
        return f"{v}[grl_index({i}, {ts[0].n}, &err, {e})]"

    def _region(self, n: Node, t: CType, ct: str, local: str) -> list[str]:
        v, start, _ = n.args
        size = self.t(v).n
        s = self.ref(start)
        if n.op == "vector-region":
            if start.kind != "const":
                e = self.fail(n, f"{n.op}: elements out of range for a vector of {size}")
                s = f"grl_index({s}, {size - t.n + 1}, &err, {e})"
            return [f"const {ct} *{local} = {self.ref(v)} + {s};"]
        return [
            f"{ct} {local}[{t.n}];",
            f"for (int i = 0; i < {t.n}; i++) "
            f"{local}[i] = {self.ref(v)}[grl_wrap({s} + i, {size})];",
        ]

    def _fold(self, n: Node, t: CType, ct: str, local: str) -> list[str]:
        op = n.op
        if op == "vector-reduce":
            from grl.compiler.operators import NUMPY_FOLDS, numpy_fold

            name = next(k for k, v in NUMPY_FOLDS.items() if v == numpy_fold(n.fn))
            init, v = n.args
            size, vt = self.t(v).n, self.t(v)
            first = self.conv(self.ref(init), self.t(init), t.kind)
            if name in ("+", "*"):
                if t.kind == "real" and name == "+":
                    first = f"({self.lit(0.0, 'real')} + {first})"  # Scheme's float +
                if t.kind == "int":
                    x = self.conv(f"{self.ref(v)}[i]", vt.scalar(), "int")
                    return [
                        f"{ct} {local} = {first};",
                        f"for (int i = 0; i < {size}; i++) "
                        f"{local} = {CHECKED[name]}({local}, {x}, &err, {self.overflow(n)});",
                    ]
                return [
                    f"{ct} {local} = {first};",
                    f"for (int i = 0; i < {size}; i++) "
                    f"{local} = {local} {name} "
                    f"{self.conv(f'{self.ref(v)}[i]', vt.scalar(), t.kind)};",
                ]
            fn = f"grl_fold_{name}_{t.kind[0]}"
            return [f"{ct} {local} = {fn}({first}, {self.ref(v)}, {size});"]
        v = n.args[0]
        vt = self.t(v)
        if op == "vector-min-region":
            start, length = n.args[1], n.args[2]
            s, k = self.ref(start), self.ref(length)
            if start.kind != "const" or length.kind != "const":  # as Python, every cycle
                e = self.fail(n, f"{op}: elements out of range for a vector of {vt.n}")
                s = f"grl_region_start({s}, {k}, {vt.n}, &err, {e})"
                k = f"grl_region_length({k}, {vt.n})"  # what is read stays in the vector
            least = f"grl_least_{t.kind[0]}({self.ref(v)} + {s}, {k})"
            return [f"{ct} {local} = {least};"]
        which = "least" if op == "vector-min" else "most"
        return [f"{ct} {local} = grl_{which}_{t.kind[0]}({self.ref(v)}, {vt.n});"]

    def _state(self, n: Node, t: CType, ct: str, local: str) -> list[str]:
        f = self.state_field(n, 0)
        op = n.op
        if op == "integrator":
            return [f"{ct} {local} = st->{f} + st->{self.state_field(n, 1)};"]
        if op in ("previous", "register"):
            if t.shape:
                return [f"const {ct} *{local} = st->{f};"]
            return [f"{ct} {local} = st->{f};"]
        if op == "latch":
            x, gate = n.args
            if t.shape:
                g = self.truth(gate, "i") if self.t(gate).shape else self.truth(gate)
                return [
                    f"{ct} {local}[{t.n}];",
                    f"for (int i = 0; i < {t.n}; i++) "
                    f"{local}[i] = {g} ? "
                    f"{self.conv(self.at(x, 'i'), self.t(x), t.kind)} : st->{f}[i];",
                ]
            x_ = self.conv(self.ref(x), self.t(x), t.kind)
            return [f"{ct} {local} = {self.truth(gate)} ? {x_} : st->{f};"]
        b = self.truth(n.args[0])
        if op == "rising-edge":
            return [f"bool {local} = {b} && !st->{f};"]
        if op == "falling-edge":
            return [f"bool {local} = !{b} && st->{f};"]
        if op == "toggle":
            return [f"bool {local} = st->{f} != ({b} && !st->{self.state_field(n, 1)});"]
        if op == "true-time":  # the start time, NaN while b is false (Python's None)
            zero = self.lit(0.0, "real")
            return [
                f"grl_real {local} = !{b} ? {zero} : (isnan(st->{f}) ? {zero} : time - st->{f});"
            ]
        raise refuse(n, f"the state element {op}")

    def next_state(self, n: Node) -> list[str]:
        """The statements writing n's next state into `nx` (a state node)."""
        f, op = self.state_field(n, 0), n.op
        t = self.t(n)
        if op == "register":
            return []
        if op == "integrator":
            x = self.conv(self.ref(n.args[0]), self.t(n.args[0]), "real")
            c = self.state_field(n, 1)
            return [f"grl_integrate(&nx.{f}, &nx.{c}, st->{f}, st->{c}, {x} * dt);"]
        if op in ("previous", "latch"):
            src = n.args[0] if op == "previous" else n
            if t.shape:
                value = self.conv(self.at(src, "i"), self.t(src), t.kind)
                return [f"for (int i = 0; i < {t.n}; i++) nx.{f}[i] = {value};"]
            return [f"nx.{f} = {self.conv(self.ref(src), self.t(src), t.kind)};"]
        b = self.truth(n.args[0])
        if op in ("rising-edge", "falling-edge"):
            return [f"nx.{f} = {b};"]
        if op == "toggle":
            return [f"nx.{f} = {self.ref(n)};", f"nx.{self.state_field(n, 1)} = {b};"]
        if op == "true-time":
            nan = self.lit(math.nan, "real")
            return [f"nx.{f} = !{b} ? {nan} : (isnan(st->{f}) ? time : st->{f});"]
        raise refuse(n, f"the state element {op}")
