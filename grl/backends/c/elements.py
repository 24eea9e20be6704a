"""Actions and plans in C: each element's code as its family emits it for the Python
step function (the element protocol, grl/signals/machine.py), translated line by line
into C. The family's code is a small, fixed part of Python (`if`/`elif`/`else` on the
plan state, comparisons, `is False` tests, writes into `__nx` and `__w`), so one
translator serves every plan form, and a form added to grl/plans/vocabulary.py compiles
to C when its code stays inside that part; a line outside it is refused, located at
the element."""

from __future__ import annotations

import ast
import re
from collections.abc import Callable

from grl.compiler.network import Node
from grl.signals.machine import Code

from .types import CType, Refused, literal
from .types import comment as safe


class Widen(Exception):
    """A write of a real into the integer register `field`: generate again with it a real."""

    def __init__(self, field: str) -> None:
        self.field = field


class Translator:
    """Python element lines → C lines. `names(local)`: the C expression and type of a
    Python name the line reads (`s12`, `__k3`), `slot(j)`: the state field of slot j
    and its type; `node_lines(node)`: the C statements of a signal a part computes."""

    def __init__(
        self,
        names: Callable[[str], tuple[str, CType]],
        slot: Callable[[int], tuple[str, CType]],
        node_lines: Callable[[Node], list[str]],
        single: bool,
    ) -> None:
        self.names = names
        self.slot = slot
        self.node_lines = node_lines
        self.single = single
        self.deferred: dict[int, str] = {}  # slot → the name of its pending __w write
        self.ps = CType("int")  # the type of the plan state being read (__ps)

    def block(self, codes: list[Code], where: Node | None, indent: str = "    ") -> list[str]:
        """The C of one element's lines, `where` its location for a refusal. A chain of
        tests of the plan state (`if __ps == 3: ... elif __ps == 5: ...`) is a `switch`."""
        out: list[str] = []
        depth: list[int] = []  # the Python indentation of each open C block
        switch: list[bool] = []  # whether that block is a case of a switch on ps

        def close() -> None:
            depth.pop()
            pad = indent + "    " * len(depth)
            if switch.pop():
                out.extend([pad + "    break;", pad + "}", pad + "}"])
            else:
                out.append(pad + "}")

        for i, code in enumerate(codes):
            text = code.text.rstrip()
            if not text.strip():
                continue
            level = len(text) - len(text.lstrip())
            body = text.strip()
            follows = body.startswith(("elif ", "else:"))  # continues the `if` at its level
            while depth and level <= depth[-1] and not (follows and level == depth[-1]):
                close()
            pad = indent + "    " * (len(depth) - 1 if follows else len(depth))
            if isinstance(code.origin, Node):  # a signal only this part reads
                out += [pad + x for x in self.node_lines(code.origin)]
                continue
            comment = ""
            if "  # " in body:
                body, comment = body.split("  # ", 1)
            note = f"  /* {safe(comment.strip())} */" if comment else ""
            if body.startswith("#"):
                out.append(f"{pad}/* {safe(body[1:].strip())} */")
                continue
            case = _STATE_TEST.fullmatch(body)
            if case and follows and switch and switch[-1]:
                out += [pad + "    break;", pad + "}", f"{pad}case {case.group(2)}: {{{note}"]
                continue
            if case and not follows and _chain(codes, i, level):
                out += [pad + "switch (ps) {", f"{pad}case {case.group(2)}: {{{note}"]
                depth.append(level)
                switch.append(True)
                continue
            c = self._statement(body, where)
            if follows:
                out.append(pad + "} " + c + note)
            else:
                out.append(pad + c + note)
                if body.endswith(":"):
                    depth.append(level)
                    switch.append(False)
        while depth:
            close()
        return out

    def _statement(self, body: str, where: Node | None) -> str:
        try:
            return self.statement(body)
        except (Refused, Widen):
            raise
        except (SyntaxError, KeyError, ValueError, TypeError, AttributeError) as e:
            span = getattr(where, "span", None)
            name = where.label if where is not None else "an element"
            if "__thunk" in body:
                raise Refused(
                    f"the C back end cannot compile a (scheme ...) step of {name}: "
                    "it runs Scheme at run time",
                    span,
                ) from None
            raise Refused(
                f"the C back end cannot compile this line of {name}: {body!r} ({type(e).__name__})",
                span,
            ) from None

    def statement(self, body: str) -> str:
        if body == "pass":
            return ";"
        if body == "else:":
            return "else {"
        for head, c in (("if ", "if"), ("elif ", "else if")):
            if body.startswith(head) and body.endswith(":"):
                test, _ = self.expr(ast.parse(body[len(head) : -1], mode="eval").body)
                return f"{c} ({_bare(test)}) {{"
        tree = ast.parse(body).body[0]
        if isinstance(tree, ast.Assign):
            value, vt = self.expr(tree.value)
            targets = [self.target(t, vt) for t in tree.targets]
            if vt.shape:  # a vector register: C copies an array element by element
                copies = " ".join(f"{t}[i] = {value}[i];" for t in targets)
                return f"for (int i = 0; i < {vt.n}; i++) {{ {copies} }}"
            return " ".join(t + " =" for t in targets) + f" {value};"
        if (
            isinstance(tree, ast.Expr)
            and isinstance(tree.value, ast.Call)
            and isinstance(tree.value.func, ast.Attribute)
            and getattr(tree.value.func.value, "id", "") == "__w"
        ):
            j_node, v_node = tree.value.args[0].elts  # type: ignore[attr-defined]
            j = j_node.value
            field, t = self.slot(j)
            value, vt = self.expr(v_node)
            self.check_write(field, t, vt)
            self.deferred[j] = field
            if vt.shape:
                return (
                    f"w_set_{field} = true; "
                    f"for (int i = 0; i < {vt.n}; i++) w_{field}[i] = {value}[i];"
                )
            return f"w_set_{field} = true; w_{field} = {value};"
        raise ValueError(body)

    def target(self, t: ast.expr, vt: CType) -> str:
        if isinstance(t, ast.Name) and t.id == "__ps":
            return "ps"
        if isinstance(t, ast.Subscript) and getattr(t.value, "id", "") == "__nx":
            field, st = self.slot(ast.literal_eval(t.slice))
            self.check_write(field, st, vt)
            return f"nx.{field}"
        raise ValueError(ast.unparse(t))

    def check_write(self, field: str, slot: CType, value: CType) -> None:
        if slot.kind == "int" and value.kind == "real" and not slot.shape:
            raise Widen(field)  # a register that starts exact and is given reals: a real
        ok = slot.kind == value.kind or (slot.kind == "real" and value.kind == "int")
        if not ok or slot.shape != value.shape:
            raise Refused(
                f"the C back end cannot compile a write of {_a(value)} into {field}, "
                f"which holds {_a(slot)} (C gives a register one type)"
            )

    def expr(self, e: ast.expr) -> tuple[str, CType]:
        if isinstance(e, ast.Constant):
            v = e.value
            kind = "bool" if type(v) is bool else "int" if type(v) is int else "real"
            return literal(v, kind, self.single), CType(kind)
        if isinstance(e, ast.Name):
            if e.id == "__ps":
                return "ps", self.ps
            if e.id == "__now":
                return "now", CType("real")
            return self.names(e.id)
        if isinstance(e, ast.Subscript) and getattr(e.value, "id", "") in ("__st", "__nx"):
            field, t = self.slot(ast.literal_eval(e.slice))
            return (f"st->{field}" if e.value.id == "__st" else f"nx.{field}"), t  # type: ignore[attr-defined]
        if isinstance(e, ast.Compare) and len(e.ops) == 1:
            left, lt = self.expr(e.left)
            right_e = e.comparators[0]
            op = e.ops[0]
            if isinstance(op, (ast.Is, ast.IsNot)) and getattr(right_e, "value", 0) is False:
                # `x is False`: only #f is false; a number never is
                truth = left if lt.kind == "bool" else "true"
                return (f"!{truth}" if isinstance(op, ast.Is) else truth), CType("bool")
            right, rt = self.expr(right_e)
            return f"({left} {_COMPARE[type(op)]} {right})", CType("bool")
        if isinstance(e, ast.BoolOp):  # on tests (booleans) only
            parts = [self.expr(v) for v in e.values]
            if any(t.kind != "bool" for _, t in parts):
                raise ValueError("and/or of a value that is not a test")
            sym = " && " if isinstance(e.op, ast.And) else " || "
            return "(" + sym.join(c for c, _ in parts) + ")", CType("bool")
        if isinstance(e, ast.UnaryOp) and isinstance(e.op, ast.Not):
            a, at = self.expr(e.operand)
            return (f"!{a}" if at.kind == "bool" else "false"), CType("bool")
        if isinstance(e, ast.BinOp) and type(e.op) in (ast.Add, ast.Sub, ast.Mult):
            a, at = self.expr(e.left)
            b, bt = self.expr(e.right)
            kind = "int" if at.kind == bt.kind == "int" else "real"
            sym = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*"}[type(e.op)]
            if kind == "real":
                a = a if at.kind == "real" else f"(grl_real){a}"
                b = b if bt.kind == "real" else f"(grl_real){b}"
            return f"({a} {sym} {b})", CType(kind)
        if isinstance(e, ast.UnaryOp) and isinstance(e.op, ast.USub):
            a, at = self.expr(e.operand)
            return f"(-{a})", at
        raise ValueError(ast.unparse(e))


_STATE_TEST = re.compile(r"(el)?if __ps == (-?\d+):")


def _chain(codes: list[Code], i: int, level: int) -> bool:
    """Whether the `if __ps == K:` at codes[i] heads a chain of such tests, each `elif
    __ps == K:`, with no `else` (a switch on the plan state)."""
    cases = 1
    for code in codes[i + 1 :]:
        text = code.text.rstrip()
        if not text.strip() or isinstance(code.origin, Node):
            continue
        at = len(text) - len(text.lstrip())
        if at > level:
            continue
        if at < level:
            break
        body = text.strip().split("  # ")[0]
        m = _STATE_TEST.fullmatch(body)
        if m is not None and m.group(1):  # another case
            cases += 1
            continue
        if body.startswith(("elif", "else")):  # a test of something else: no switch
            return False
        break
    return cases > 1


_COMPARE = {ast.Eq: "==", ast.NotEq: "!=", ast.Lt: "<", ast.Gt: ">", ast.LtE: "<=", ast.GtE: ">="}


def _bare(test: str) -> str:
    """`test` without the parentheses enclosing all of it (clang warns of `if ((a == b))`)."""
    if not (test.startswith("(") and test.endswith(")")):
        return test
    depth = 0
    for i, ch in enumerate(test):
        depth += {"(": 1, ")": -1}.get(ch, 0)
        if depth == 0 and i < len(test) - 1:
            return test
    return _bare(test[1:-1])


def _a(t: CType) -> str:
    word = {"bool": "a boolean", "int": "an integer", "real": "a real"}[t.kind]
    return f"{word} vector of {t.n}" if t.shape else word
