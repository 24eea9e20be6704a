"""The derived forms of R7RS 4.2-4.3 that compile to their own nodes: define-values
and let-values, define-record-type, parameterize, guard, delay and delay-force
(promises), case-lambda."""

from __future__ import annotations

from collections.abc import Callable

from grl.errors import SchemeError
from grl.reader.datum import NIL, UNSPECIFIED, Pair, make_list
from grl.scheme.compiler import (
    Compiler,
    Located,
    Node,
    TopScope,
    bad_syntax,
    items,
    special,
    syntax_error,
)
from grl.scheme.dynamic import Clause, GuardEscape, GuardFrame, handlers, payload
from grl.scheme.forms import BODY_REWRITES, _shape
from grl.scheme.primitives import Parameter, fail
from grl.scheme.procedures import CaseLambda, Frame, apply_procedure, resolve
from grl.scheme.records import make_record_type
from grl.scheme.scope import (
    GlobalCell,
    Identifier,
    Scope,
    global_cell,
    identifier_symbol,
    identifiers,
    is_identifier,
)
from grl.scheme.values import as_tuple
from grl.source import Span

# --- multiple values -------------------------------------------------------------


def _destructure(
    formals: object, shape: str, form: Pair, span: Span | None
) -> tuple[list[Identifier], Identifier | None]:
    """The required names of `formals` and its rest name (None if it has none)."""
    names = []
    p = formals
    while type(p) is Pair:
        if not is_identifier(p.car):
            raise bad_syntax(form, shape, span, "formals must be identifiers")
        names.append(p.car)
        p = p.cdr
    if p is NIL:
        return names, None
    if not is_identifier(p):
        raise bad_syntax(form, shape, span, "formals must be identifiers")
    return names, p


def _split_values(
    vals: tuple[object, ...], nreq: int, rest: bool, span: Span | None
) -> list[object]:
    if len(vals) < nreq or (not rest and len(vals) != nreq):
        raise fail(f"expected {'at least ' if rest else ''}{nreq} values, got {len(vals)}").located(
            span
        )
    out = list(vals[:nreq])
    if rest:
        out.append(make_list(vals[nreq:]))
    return out


@special("define-values", "(define-values formals expression)")
def _define_values(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (define-values formals expression), at top level
    shape = _shape("define-values")
    parts = items(form, shape, span)
    if len(parts) != 3:
        raise bad_syntax(form, shape, span)
    if type(scope) is not TopScope:
        raise syntax_error("define-values: bad syntax (not allowed here)", span)
    names, rest = _destructure(parts[1][0], shape, form, span)
    cells = [global_cell(c.globals, identifier_symbol(n)) for n in names + ([rest] if rest else [])]
    value = c.compile(parts[2][0], scope, False, parts[2][1] or span)
    nreq, has_rest = len(names), rest is not None

    def node(env: Frame) -> object:
        for cell, v in zip(
            cells, _split_values(as_tuple(resolve(value(env))), nreq, has_rest, span)
        ):
            cell.value = v
        return UNSPECIFIED

    return node


def _body_define_values(c: Compiler, form: Pair, scope: Scope, span: Span | None) -> list[Located]:
    # internal (define-values (a b . r) e) → (define tmp (vals e)) (define a (ref tmp 0)) ...
    shape = _shape("define-values")
    parts = items(form, shape, span)
    if len(parts) != 3:
        raise bad_syntax(form, shape, span)
    names, rest = _destructure(parts[1][0], shape, form, span)
    q = c.alias("quote")
    nreq, has_rest = len(names), rest is not None
    tmp = c.alias("values")

    def collect(producer: object) -> list[object]:
        return _split_values(as_tuple(apply_procedure(producer, ())), nreq, has_rest, span)

    thunk = make_list([c.alias("lambda"), NIL, parts[2][0]])
    out: list[Located] = [
        (make_list([c.alias("define"), tmp, make_list([make_list([q, collect]), thunk])]), span)
    ]
    for i, n in enumerate(names + ([rest] if rest else [])):
        ref = make_list([make_list([q, _nth]), tmp, i])
        out.append((make_list([c.alias("define"), n, ref]), span))
    return out


BODY_REWRITES["define-values"] = _body_define_values


def _nth(values: list[object], i: int) -> object:
    return values[i]


def _let_values(
    c: Compiler,
    form: Pair,
    scope: Scope,
    tail: bool,
    span: Span | None,
    name: str,
    sequential: bool,
) -> Node:
    # (let-values (((formals) expr) ...) body ...)
    shape = _shape(name)
    parts = items(form, shape, span)
    if len(parts) < 3:
        raise bad_syntax(form, shape, span)
    inner = Scope(scope, scope.frame)
    steps: list[tuple[Node, list[int], int, bool]] = []
    for b, bspan in items(parts[1][0], shape, span):
        bp = items(b, shape, bspan or span) if type(b) is Pair else []
        if len(bp) != 2:
            raise bad_syntax(form, shape, bspan or span, "each binding must be (formals init)")
        value = c.compile(bp[1][0], inner if sequential else scope, False, bp[1][1] or span)
        names, rest = _destructure(bp[0][0], shape, form, bspan or span)
        if sequential:
            inner = Scope(inner, scope.frame)
        slots = [inner.new_var(n).index for n in names + ([rest] if rest else [])]
        steps.append((value, slots, len(names), rest is not None))
    body = c.compile_body(parts[2:], inner, span, shape, tail)

    def node(env: Frame) -> object:
        pending: list[tuple[list[int], list[object]]] = []
        for value, slots, nreq, has_rest in steps:
            vals = _split_values(as_tuple(resolve(value(env))), nreq, has_rest, span)
            if sequential:
                for i, v in zip(slots, vals):
                    env[i] = v
            else:
                pending.append((slots, vals))
        for slots, vals in pending:
            for i, v in zip(slots, vals):
                env[i] = v
        return body(env)

    return node


@special("let-values", "(let-values ((formals init) ...) body ...)")
def _let_values_form(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    return _let_values(c, form, scope, tail, span, "let-values", False)


@special("let*-values", "(let*-values ((formals init) ...) body ...)")
def _let_star_values_form(
    c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None
) -> Node:
    return _let_values(c, form, scope, tail, span, "let*-values", True)


# --- records ---------------------------------------------------------------------


def _record_definitions(c: Compiler, form: Pair, scope: Scope, span: Span | None) -> list[Located]:
    # (define-record-type <name> (ctor field ...) pred (field accessor [modifier]) ...)
    shape = _shape("define-record-type")
    parts = items(form, shape, span)
    if len(parts) < 3:
        raise bad_syntax(form, shape, span)
    tname = parts[1][0]
    if not is_identifier(tname):
        raise bad_syntax(form, shape, span, "the type name must be an identifier")
    fields: list[list[Identifier]] = []
    for f, fspan in parts[4:]:
        fp = identifiers([x for x, _ in items(f, shape, fspan or span)] if type(f) is Pair else [f])
        if not fp or len(fp) > 3:
            raise bad_syntax(
                form, shape, fspan or span, "each field must be (field accessor [modifier])"
            )
        fields.append(fp)
    field_names = [identifier_symbol(fp[0]).name for fp in fields]
    ctor = parts[2][0]
    ctor_name: Identifier | None
    if ctor is False or ctor is NIL:
        ctor_name, ctor_fields = None, []
    elif is_identifier(ctor):
        ctor_name, ctor_fields = ctor, field_names
    else:
        cp = identifiers([x for x, _ in items(ctor, shape, span)])
        if not cp:
            raise bad_syntax(form, shape, span, "bad constructor spec")
        ctor_name, ctor_fields = cp[0], [identifier_symbol(x).name for x in cp[1:]]
        unknown = [n for n in ctor_fields if n not in field_names]
        if unknown:
            raise bad_syntax(form, shape, span, f"constructor names unknown field {unknown[0]}")
    pname = parts[3][0] if len(parts) > 3 else False
    rt = make_record_type(identifier_symbol(tname).name, field_names)
    q, d = c.alias("quote"), c.alias("define")

    def define(name: Identifier, value: object) -> Located:
        return (make_list([d, name, make_list([q, value])]), span)

    out = [define(tname, rt)]
    if ctor_name is not None:
        out.append(
            define(ctor_name, rt.constructor(identifier_symbol(ctor_name).name, ctor_fields))
        )
    if is_identifier(pname):
        out.append(define(pname, rt.predicate(identifier_symbol(pname).name)))
    for fp in fields:
        field = identifier_symbol(fp[0]).name
        if len(fp) > 1:
            out.append(define(fp[1], rt.accessor(identifier_symbol(fp[1]).name, field)))
        if len(fp) > 2:
            out.append(define(fp[2], rt.modifier(identifier_symbol(fp[2]).name, field)))
    return out


@special(
    "define-record-type",
    "(define-record-type name (constructor field ...) predicate (field accessor [modifier]) ...)",
)
def _define_record_type(
    c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None
) -> Node:
    if type(scope) is not TopScope:
        raise syntax_error("define-record-type: bad syntax (not allowed here)", span)
    return c.compile_seq(_record_definitions(c, form, scope, span), scope, False, span)


BODY_REWRITES["define-record-type"] = _record_definitions


# --- parameterize, guard, promises, case-lambda ------------------------------------


@special("parameterize", "(parameterize ((parameter value) ...) body ...)")
def _parameterize(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (parameterize ((p v) ...) body ...): rebinds for the body's dynamic extent
    shape = _shape("parameterize")
    parts = items(form, shape, span)
    if len(parts) < 3:
        raise bad_syntax(form, shape, span)
    binds = []
    for b, bspan in items(parts[1][0], shape, span):
        bp = items(b, shape, bspan or span) if type(b) is Pair else []
        if len(bp) != 2:
            raise bad_syntax(form, shape, bspan or span, "each binding must be (parameter value)")
        binds.append(
            (
                c.compile(bp[0][0], scope, False, bp[0][1] or span),
                c.compile(bp[1][0], scope, False, bp[1][1] or span),
            )
        )
    body = c.compile_body(parts[2:], Scope(scope, scope.frame), span, shape, False)

    def node(env: Frame) -> object:
        params = []
        for pn, vn in binds:
            p = pn(env)
            if type(p) is not Parameter:
                raise fail("parameterize: not a parameter object:", p).located(span)
            v = vn(env)
            if p.converter is not None:
                v = apply_procedure(p.converter, (v,))
            params.append((p, v))
        saved = [(p, p.value) for p, _ in params]
        for p, v in params:
            p.value = v
        try:
            return resolve(body(env))
        finally:
            for p, old in saved:
                p.value = old

    return node


@special("guard", "(guard (variable clause ...) body ...)")
def _guard(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (guard (var clause ...) body ...): clauses as in cond; if none matches, the
    # raise continues to the outer handlers (see dynamic.GuardFrame)
    shape = _shape("guard")
    parts = items(form, shape, span)
    if len(parts) < 3 or type(parts[1][0]) is not Pair or not is_identifier(parts[1][0].car):
        raise bad_syntax(form, shape, span)
    body = c.compile_body(parts[2:], Scope(scope, scope.frame), span, shape, False)
    inner = Scope(scope, scope.frame)
    var_slot = inner.new_var(parts[1][0].car).index
    clauses = [
        _guard_clause(c, cl, inner, cspan or span, form, shape)
        for cl, cspan in items(parts[1][0].cdr, shape, span)
    ]

    def select(env: Frame, obj: object) -> Clause | None:
        env[var_slot] = obj
        for test, run in clauses:
            v = True if test is None else resolve(test(env))
            if v is not False:
                return run, v
        return None

    def node(env: Frame) -> object:
        stack = handlers()
        n = len(stack)
        frame = GuardFrame(lambda obj: select(env, obj))
        stack.append(frame)
        try:
            try:
                return resolve(body(env))
            finally:
                del stack[n:]
        except GuardEscape as jump:
            if jump.frame is not frame:
                raise
            run, v = jump.clause
        except SchemeError as e:
            # an error a primitive raised: it has unwound to here already
            found = select(env, payload(e))
            if found is None:
                raise
            run, v = found
        return run(env, v)

    return node


_ClauseBody = Callable[[Frame, object], object]
"""What a guard clause runs: `run(env, v)`, with `v` the value of its test."""


def _guard_clause(
    c: Compiler, clause: object, scope: Scope, span: Span | None, form: Pair, shape: str
) -> tuple[Node | None, _ClauseBody]:
    """(test → run) for one guard clause; test None for else."""
    if type(clause) is not Pair:
        raise bad_syntax(form, shape, span, "each clause must be a list")
    cp = items(clause, shape, span)
    head = cp[0][0]
    if (
        is_identifier(head)
        and identifier_symbol(head).name == "else"
        and type(scope.lookup(head)) is GlobalCell
    ):
        body = c.compile_seq(cp[1:], scope, False, span)
        return None, lambda env, v: resolve(body(env))
    test = c.compile(head, scope, False, cp[0][1] or span)
    if len(cp) == 3 and is_identifier(cp[1][0]) and identifier_symbol(cp[1][0]).name == "=>":
        receiver = c.compile(cp[2][0], scope, False, cp[2][1] or span)
        return test, lambda env, v: apply_procedure(receiver(env), (v,))
    if len(cp) == 1:
        return test, lambda env, v: v
    body = c.compile_seq(cp[1:], scope, False, span)
    return test, lambda env, v: resolve(body(env))


Thunk = Callable[[], tuple[bool, object]]
"""A promise's computation: `thunk()` gives (is the value a promise to chain to, value)."""


class Promise:
    """A promise of `delay`, `delay-force` or `make-promise`."""

    __slots__ = ("done", "value", "thunk")

    def __init__(self, done: bool, value: object = None, thunk: Thunk | None = None) -> None:
        self.done = done
        self.value = value
        self.thunk = thunk

    def scheme_repr(self) -> str:
        return "#<promise>"


def force(promise: object) -> object:
    """`force`, iterative for chains of delay-force (R7RS 4.2.5)."""
    if type(promise) is not Promise:
        return promise
    while not promise.done:
        assert promise.thunk is not None  # a promise not yet done has its computation
        forced_into, v = promise.thunk()
        if promise.done:
            break
        if not forced_into:
            promise.done, promise.value = True, v
        elif type(v) is not Promise:
            raise fail("force: delay-force expression did not give a promise:", v)
        elif v.done:
            promise.done, promise.value = True, v.value
        else:
            promise.thunk = v.thunk
            v.thunk = lambda: (True, promise)  # share: forcing v later forces this promise
    return promise.value


def _promise_form(
    c: Compiler, form: Pair, scope: Scope, span: Span | None, name: str, chain: bool
) -> Node:
    parts = items(form, _shape(name), span)
    if len(parts) != 2:
        raise bad_syntax(form, _shape(name), span)
    expr = c.compile(parts[1][0], scope, False, parts[1][1] or span)
    return lambda env: Promise(False, thunk=lambda: (chain, resolve(expr(env))))


@special("delay", "(delay expression)")
def _delay(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    return _promise_form(c, form, scope, span, "delay", False)


@special("delay-force", "(delay-force expression)")
def _delay_force(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    return _promise_form(c, form, scope, span, "delay-force", True)


@special("case-lambda", "(case-lambda (formals body ...) ...)")
def _case_lambda(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (case-lambda (formals body ...) ...)
    shape = _shape("case-lambda")
    makers = []
    for cl, cspan in items(form, shape, span)[1:]:
        cp = items(cl, shape, cspan or span) if type(cl) is Pair else []
        if len(cp) < 2:
            raise bad_syntax(form, shape, cspan or span, "each clause must be (formals body ...)")
        makers.append(
            c.compile_lambda(cp[0][0], cp[1:], scope, cspan or span, "case-lambda", shape)
        )
    return lambda env: CaseLambda([m(env) for m in makers], "case-lambda")


__all__ = ["Promise", "force"]
