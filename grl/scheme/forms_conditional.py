"""The conditionals of R7RS chapter 4 (4.2.1): and, or, when, unless, cond and case,
compiled to nodes.

Each is signal-aware: with a test that is a run-time value (a signal) it builds a
multiplexer (`LiftHooks.mux`) instead of choosing when the program is built.
"""

from __future__ import annotations

from grl.errors import SchemeError
from grl.reader.datum import UNSPECIFIED, Pair, eqv
from grl.scheme import nodes
from grl.scheme.compiler import Compiler, Node, bad_syntax, items, special
from grl.scheme.forms import _is, _shape
from grl.scheme.nodes import mux as _mux
from grl.scheme.primitives import RuntimeValue
from grl.scheme.procedures import Closure, Frame, TailCall, resolve
from grl.scheme.scope import Scope, strip
from grl.source import Span


def _junction(
    c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None, name: str
) -> Node:
    # (and test ...) / (or test ...), signal-aware: (and s x) is (if s x #f),
    # (or s x) is (if s s x)
    is_and = name == "and"
    parts = items(form, _shape(name), span)[1:]
    if not parts:
        return nodes.constant_node(is_and)
    ns = [
        c.compile(x, scope, tail and i == len(parts) - 1, s or span)
        for i, (x, s) in enumerate(parts)
    ]
    if len(ns) == 1:
        return ns[0]
    last = len(ns) - 1

    def run(env: Frame, i: int) -> object:
        while True:
            v = ns[i](env)
            if i == last:
                return v
            if type(v) is not bool and isinstance(v, RuntimeValue):
                rest = resolve(run(env, i + 1))
                return _mux(v, rest, False) if is_and else _mux(v, v, rest)
            if (v is False) == is_and:  # and stops at #f, or at a true value
                return v
            i += 1

    return lambda env: run(env, 0)


@special("and", "(and test ...)")
def _and(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    return _junction(c, form, scope, tail, span, "and")


@special("or", "(or test ...)")
def _or(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    return _junction(c, form, scope, tail, span, "or")


@special("when", "(when test form ...)")
def _when(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (when test form ...)
    parts = items(form, _shape("when"), span)
    if len(parts) < 3:
        raise bad_syntax(form, _shape("when"), span, "no body")
    test = c.compile(parts[1][0], scope, False, parts[1][1] or span)
    return nodes.if_node(
        test, c.compile_seq(parts[2:], scope, tail, span), nodes.constant_node(UNSPECIFIED)
    )


@special("unless", "(unless test form ...)")
def _unless(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (unless test form ...)
    parts = items(form, _shape("unless"), span)
    if len(parts) < 3:
        raise bad_syntax(form, _shape("unless"), span, "no body")
    test = c.compile(parts[1][0], scope, False, parts[1][1] or span)
    return nodes.if_node(
        test, nodes.constant_node(UNSPECIFIED), c.compile_seq(parts[2:], scope, tail, span)
    )


def _arrow_node(test: Node, receiver: Node, span: Span | None, tail: bool, rest: Node) -> Node:
    # (test => receiver): call the receiver on the test's value
    def node(env: Frame) -> object:
        t = test(env)
        if t is False:
            return rest(env)
        f = receiver(env)
        from grl.scheme.procedures import apply_procedure

        if isinstance(t, RuntimeValue):
            return _mux(t, apply_procedure(f, (t,)), resolve(rest(env)))
        if tail and type(f) is Closure:
            return TailCall(f, (t,))
        try:
            return apply_procedure(f, (t,))
        except SchemeError as e:
            raise nodes.locate(e, span, f) from None

    return node


@special("cond", "(cond (test expression ...) ... [(else expression ...)])")
def _cond(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (cond (test expr ...) ... (test => receiver) ... (else expr ...))
    shape = _shape("cond")
    clauses = items(form, shape, span)[1:]
    result = nodes.constant_node(UNSPECIFIED)
    for i in range(len(clauses) - 1, -1, -1):
        clause, cspan = clauses[i]
        cspan = cspan or span
        if type(clause) is not Pair:
            raise bad_syntax(form, shape, cspan, "each clause must be a list")
        parts = items(clause, shape, cspan)
        if _is(parts[0][0], "else", scope):
            if i != len(clauses) - 1:
                raise bad_syntax(form, shape, span, "else must be the last clause")
            if len(parts) < 2:
                raise bad_syntax(form, shape, cspan, "empty else clause")
            result = c.compile_seq(parts[1:], scope, tail, cspan)
            continue
        test = c.compile(parts[0][0], scope, False, parts[0][1] or cspan)
        if len(parts) >= 2 and _is(parts[1][0], "=>", scope):
            if len(parts) != 3:
                raise bad_syntax(form, shape, cspan, "=> takes exactly one receiver")
            receiver = c.compile(parts[2][0], scope, False, parts[2][1] or cspan)
            result = _arrow_node(test, receiver, cspan, tail, result)
        elif len(parts) == 1:
            result = _test_only(test, result)
        else:
            result = nodes.if_node(test, c.compile_seq(parts[1:], scope, tail, cspan), result)
    return result


def _test_only(test: Node, rest: Node) -> Node:
    # (cond (test) ...): the value of the test if true
    def node(env: Frame) -> object:
        t = test(env)
        if t is False:
            return rest(env)
        if type(t) is not bool and isinstance(t, RuntimeValue):
            return _mux(t, t, resolve(rest(env)))
        return t

    return node


@special("case", "(case key ((datum ...) expression ...) ... [(else expression ...)])")
def _case(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (case key ((d ...) e ...) ... (else e ...)), with => in clauses allowed
    shape = _shape("case")
    parts = items(form, shape, span)
    if len(parts) < 2:
        raise bad_syntax(form, shape, span, "no key")
    key = c.compile(parts[1][0], scope, False, parts[1][1] or span)
    clauses: list[_CaseClause] = []
    default: tuple[bool, Node] | None = None
    for clause, cspan in parts[2:]:
        cspan = cspan or span
        if type(clause) is not Pair:
            raise bad_syntax(form, shape, cspan, "each clause must be a list")
        cp = items(clause, shape, cspan)
        if len(cp) < 2:
            raise bad_syntax(form, shape, cspan, "empty clause")
        arrow = _is(cp[1][0], "=>", scope)
        body = (
            c.compile(cp[2][0], scope, False, cspan)
            if arrow
            else c.compile_seq(cp[1:], scope, tail, cspan)
        )
        if _is(cp[0][0], "else", scope):
            default = (arrow, body)
            continue
        datums = [strip(d) for d, _ in items(cp[0][0], shape, cspan)]
        clauses.append((datums, arrow, body))
    return _case_node(key, clauses, default, tail, span)


_CaseClause = tuple[list[object], bool, Node]
"""A clause of `case`: its data, whether it is `=>`, and its body (or receiver)."""


def _case_node(
    key: Node,
    clauses: list[_CaseClause],
    default: tuple[bool, Node] | None,
    tail: bool,
    span: Span | None,
) -> Node:
    from grl.scheme.primitives import PRIMITIVES
    from grl.scheme.procedures import apply_procedure

    def run(arrow: bool, body: Node, key_value: object, env: Frame) -> object:
        if not arrow:
            return body(env)
        f = body(env)
        return TailCall(f, (key_value,)) if tail else apply_procedure(f, (key_value,))

    def node(env: Frame) -> object:
        k = key(env)
        if type(k) is not bool and isinstance(k, RuntimeValue):
            return lifted(k, env)
        for datums, arrow, body in clauses:
            for d in datums:
                if eqv(k, d):
                    return run(arrow, body, k, env)
        if default is not None:
            return run(default[0], default[1], k, env)
        return UNSPECIFIED

    def lifted(key_value: RuntimeValue, env: Frame) -> object:
        eqv_p = PRIMITIVES["eqv?"]
        result = resolve(run(default[0], default[1], key_value, env)) if default else UNSPECIFIED
        for datums, arrow, body in reversed(clauses):
            value = resolve(run(arrow, body, key_value, env))
            for d in reversed(datums):
                result = _mux(eqv_p(key_value, d), value, result)
        return result

    return node
