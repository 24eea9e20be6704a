"""The core special forms of R7RS chapter 4, compiled to nodes.

Each handler starts with the form it compiles. Derived forms that read best as a
rewrite (`let*`, `do`) are rewritten into core forms whose keywords are aliases of
the global ones, so a user's local binding of `if` or `let` cannot change them.
"""

from __future__ import annotations

from grl.reader.datum import NIL, UNSPECIFIED, Pair, eqv, make_list
from grl.scheme import nodes
from grl.scheme.compiler import (
    Compiler,
    Macro,
    SpecialForm,
    TopScope,
    bad_syntax,
    items,
    special,
    syntax_error,
)
from grl.scheme.primitives import LiftHooks, RuntimeValue
from grl.scheme.procedures import Closure, TailCall, resolve, run_closure
from grl.scheme.scope import (
    GlobalCell,
    LocalVar,
    Scope,
    frame_depth,
    global_cell,
    identifier_symbol,
    is_identifier,
    strip,
)


def _shape(name: str) -> str:
    from grl.scheme.compiler import SPECIAL_FORMS

    return SPECIAL_FORMS[name].shape


def _is(x: object, name: str, scope: Scope) -> bool:
    """Is `x` the auxiliary keyword `name` (else, =>), not shadowed by a local binding?"""
    return (
        is_identifier(x)
        and identifier_symbol(x).name == name
        and type(scope.lookup(x)) is GlobalCell
    )


# --- quote, if, set!, define, lambda, begin --------------------------------------


@special("quote", "(quote datum)")
def _quote(c: Compiler, form, scope, tail, span):
    # (quote datum)
    parts = items(form, _shape("quote"), span)
    if len(parts) != 2:
        raise bad_syntax(form, _shape("quote"), span)
    return nodes.constant_node(strip(parts[1][0]))


@special("if", "(if test consequent [alternative])")
def _if(c: Compiler, form, scope, tail, span):
    # (if test consequent [alternative])
    parts = items(form, _shape("if"), span)
    if len(parts) not in (3, 4):
        raise bad_syntax(
            form, _shape("if"), span, "too few parts" if len(parts) < 3 else "too many parts"
        )
    test = c.compile(parts[1][0], scope, False, parts[1][1] or span)
    then = c.compile(parts[2][0], scope, tail, parts[2][1] or span)
    alt = (
        c.compile(parts[3][0], scope, tail, parts[3][1] or span)
        if len(parts) == 4
        else nodes.constant_node(UNSPECIFIED)
    )
    return nodes.if_node(test, then, alt)


@special("set!", "(set! variable expression)")
def _set(c: Compiler, form, scope, tail, span):
    # (set! variable expression)
    parts = items(form, _shape("set!"), span)
    if len(parts) != 3 or not is_identifier(parts[1][0]):
        raise bad_syntax(form, _shape("set!"), span)
    value = c.compile(parts[2][0], scope, False, parts[2][1] or span)
    b = scope.lookup(parts[1][0])
    if type(b) is LocalVar:
        return nodes.local_set_node(frame_depth(scope.frame, b.frame), b.index, value)
    if type(b) is not GlobalCell or type(b.value) is SpecialForm or isinstance(b.value, Macro):
        raise syntax_error(
            f"set!: {identifier_symbol(parts[1][0]).name} is a syntactic keyword, not a variable",
            span,
        )
    cell, vspan = b, parts[1][1] or span

    def node(env):
        v = value(env)
        if cell.value is nodes.UNBOUND:
            raise nodes.fail(f"set!: unbound variable: {cell.name.name}").located(vspan)
        cell.value = v
        return UNSPECIFIED

    return node


def definition_parts(c: Compiler, form, span) -> tuple:
    """(define name expr) or (define (name . formals) body ...) → (name, (expr, span))."""
    shape = _shape("define")
    parts = items(form, shape, span)
    if len(parts) < 2:
        raise bad_syntax(form, shape, span)
    target = parts[1][0]
    if is_identifier(target):
        if len(parts) > 3:
            raise bad_syntax(form, shape, span, "too many parts")
        value = parts[2] if len(parts) == 3 else (UNSPECIFIED, span)
        return target, value
    if type(target) is Pair and is_identifier(target.car):
        if len(parts) < 3:
            raise bad_syntax(form, shape, span, "empty body")
        lam = Pair(c.alias("lambda"), Pair(target.cdr, form.cdr.cdr), span)
        return target.car, (NamedLambda(lam, identifier_symbol(target.car).name), span)
    raise bad_syntax(form, shape, span)


class NamedLambda:
    """A lambda form with the name of the definition it came from (for messages)."""

    __slots__ = ("form", "name")

    def __init__(self, form: Pair, name: str) -> None:
        self.form = form
        self.name = name


def compile_value(c: Compiler, value: tuple, scope: Scope, name: str, span):
    """Compile a definition's value; a lambda gets the defined name."""
    x, vspan = value
    if type(x) is NamedLambda:
        return _lambda_named(c, x.form, scope, vspan or span, x.name)
    if type(x) is Pair and c.keyword(x.car, scope) is _special_form("lambda"):
        return _lambda_named(c, x, scope, x.span or vspan or span, name)
    return c.compile(x, scope, False, vspan or span)


def _special_form(name: str) -> SpecialForm:
    from grl.scheme.compiler import SPECIAL_FORMS

    return SPECIAL_FORMS[name]


@special("define", "(define name expression) or (define (name . formals) body ...)")
def _define(c: Compiler, form, scope, tail, span):
    # (define name expression) | (define (name . formals) body ...)
    name, value = definition_parts(c, form, span)
    if type(scope) is not TopScope:
        raise syntax_error(
            "define: bad syntax (a definition is not allowed here; "
            "definitions go at the top level or at the start of a body)",
            span,
        )
    sym = identifier_symbol(name)
    cell = global_cell(c.globals, sym)
    vnode = compile_value(c, value, scope, sym.name, span)

    def node(env):
        cell.value = vnode(env)
        return UNSPECIFIED

    return node


@special("lambda", "(lambda formals body ...)")
def _lambda(c: Compiler, form, scope, tail, span):
    # (lambda formals body ...)
    return _lambda_named(c, form, scope, span, "anonymous procedure")


def _lambda_named(c: Compiler, form, scope, span, name: str):
    parts = items(form, _shape("lambda"), span)
    if len(parts) < 3:
        raise bad_syntax(form, _shape("lambda"), span, "empty body")
    return c.compile_lambda(parts[1][0], parts[2:], scope, span, name)


@special("begin", "(begin form ...)")
def _begin(c: Compiler, form, scope, tail, span):
    # (begin form ...): at top level its definitions are global
    parts = items(form, _shape("begin"), span)[1:]
    if type(scope) is TopScope:
        return c.compile_seq(parts, scope, tail, span)
    if not parts:
        raise bad_syntax(form, _shape("begin"), span, "empty begin in an expression")
    return c.compile_seq(parts, scope, tail, span)


def body_definitions(c: Compiler, x: object, scope: Scope, span):
    """What a body form defines: None (an expression), ('splice', forms),
    or ('define', name, (value, span))."""
    if type(x) is not Pair:
        return None
    kw = c.keyword(x.car, scope)
    if kw is None or type(kw) is not SpecialForm:
        return None
    if kw.name == "begin":
        return ("splice", items(x, kw.shape, x.span or span)[1:])
    if kw.name == "define":
        name, value = definition_parts(c, x, x.span or span)
        if (
            type(value[0]) is not NamedLambda
            and type(value[0]) is Pair
            and c.keyword(value[0].car, scope) is _special_form("lambda")
        ):
            value = (NamedLambda(value[0], identifier_symbol(name).name), value[1])
        return ("define", name, value)
    rewrite = BODY_REWRITES.get(kw.name)
    if rewrite is not None:
        return ("splice", rewrite(c, x, scope, x.span or span))
    return None


BODY_REWRITES: dict = {}
"""Definition forms other than define/begin (define-values, define-record-type,
define-syntax): name → rewrite(c, form, scope, span) giving body forms."""


# --- let and friends -------------------------------------------------------------


def _bindings(form, bindings, shape, span) -> list:
    out = []
    # errors point at the whole form: "let: bad syntax ... in (let ((x)) x)"
    for b, _ in items(bindings, shape, span):
        parts = items(b, shape, span) if type(b) is Pair else None
        if not parts or len(parts) != 2 or not is_identifier(parts[0][0]):
            raise bad_syntax(form, shape, span, "each binding must be (variable init)")
        out.append((parts[0][0], parts[1]))
    return out


@special("let", "(let ((variable init) ...) body ...) or (let name ((variable init) ...) body ...)")
def _let(c: Compiler, form, scope, tail, span):
    # (let ((v init) ...) body ...) | (let name ((v init) ...) body ...)
    shape = _shape("let")
    parts = items(form, shape, span)
    if len(parts) < 3:
        raise bad_syntax(form, shape, span, "too few parts")
    if is_identifier(parts[1][0]):
        return _named_let(c, form, parts, scope, tail, span)
    binds = _bindings(form, parts[1][0], shape, span)
    inits = [c.compile(x, scope, False, s or span) for _, (x, s) in binds]
    inner = Scope(scope, scope.frame)
    seen = set()
    slots = []
    for v, _ in binds:
        if v in seen:
            raise bad_syntax(form, shape, span, f"duplicate variable {identifier_symbol(v).name}")
        seen.add(v)
        slots.append(inner.new_var(v).index)
    body = c.compile_body(parts[2:], inner, span, shape, tail)
    return _assign_then(slots, inits, body, parallel=True)


def _assign_then(slots: list, inits: list, body, parallel: bool):
    if len(slots) == 1:
        (i0,), (n0,) = slots, inits

        def node1(env):
            env[i0] = n0(env)
            return body(env)

        return node1
    pairs = tuple(zip(slots, inits))
    if parallel:

        def node(env):
            vals = [n(env) for _, n in pairs]
            for (i, _), v in zip(pairs, vals):
                env[i] = v
            return body(env)

        return node

    def seq(env):
        for i, n in pairs:
            env[i] = n(env)
        return body(env)

    return seq


def _named_let(c: Compiler, form, parts, scope, tail, span):
    # (let name ((v init) ...) body ...)
    shape = _shape("let")
    if len(parts) < 4:
        raise bad_syntax(form, shape, span, "empty body")
    name = parts[1][0]
    binds = _bindings(form, parts[2][0], shape, span)
    inits = [c.compile(x, scope, False, s or span) for _, (x, s) in binds]
    inner = Scope(scope, scope.frame)
    loop_var = inner.new_var(name)
    params = make_list([v for v, _ in binds])
    make = c.compile_lambda(params, parts[3:], inner, span, identifier_symbol(name).name, shape)
    slot = loop_var.index

    def node(env):
        f = make(env)
        env[slot] = f
        args = tuple(i(env) for i in inits)
        if tail:
            return TailCall(f, args)
        return run_closure(f, args)

    return node


@special("let*", "(let* ((variable init) ...) body ...)")
def _let_star(c: Compiler, form, scope, tail, span):
    # (let* ((v init) ...) body ...): each init sees the variables before it
    shape = _shape("let*")
    parts = items(form, shape, span)
    if len(parts) < 3:
        raise bad_syntax(form, shape, span, "too few parts")
    binds = _bindings(form, parts[1][0], shape, span)
    inner = scope
    slots, inits = [], []
    for v, (x, s) in binds:
        inits.append(c.compile(x, inner, False, s or span))
        inner = Scope(inner, scope.frame)
        slots.append(inner.new_var(v).index)
    if not binds:
        inner = Scope(scope, scope.frame)
    body = c.compile_body(parts[2:], inner, span, shape, tail)
    if not slots:
        return body
    return _assign_then(slots, inits, body, parallel=False)


def _letrec(c: Compiler, form, scope, tail, span, name):
    # (letrec ((v init) ...) body ...): inits see all the variables
    shape = _shape(name)
    parts = items(form, shape, span)
    if len(parts) < 3:
        raise bad_syntax(form, shape, span, "too few parts")
    binds = _bindings(form, parts[1][0], shape, span)
    inner = Scope(scope, scope.frame)
    vars_ = [inner.new_var(v, checked=True) for v, _ in binds]
    inits = [
        compile_value(c, (x, s), inner, identifier_symbol(v).name, span) for v, (x, s) in binds
    ]
    body = c.compile_body(parts[2:], inner, span, shape, tail)
    if not vars_:
        return body
    return _assign_then([v.index for v in vars_], inits, body, parallel=False)


@special("letrec", "(letrec ((variable init) ...) body ...)")
def _letrec_form(c, form, scope, tail, span):
    return _letrec(c, form, scope, tail, span, "letrec")


@special("letrec*", "(letrec* ((variable init) ...) body ...)")
def _letrec_star(c, form, scope, tail, span):
    return _letrec(c, form, scope, tail, span, "letrec*")


@special("do", "(do ((variable init [step]) ...) (test expression ...) command ...)")
def _do(c: Compiler, form, scope, tail, span):
    # (do ((v init step) ...) (test res ...) cmd ...)
    #   => (let %loop ((v init) ...) (if test (begin #!unspecified res ...)
    #                                    (begin cmd ... (%loop step ...))))
    shape = _shape("do")
    parts = items(form, shape, span)
    if len(parts) < 3 or type(parts[2][0]) is not Pair:
        raise bad_syntax(form, shape, span)
    specs = []
    for b, bspan in items(parts[1][0], shape, span):
        bp = items(b, shape, bspan or span) if type(b) is Pair else []
        if len(bp) not in (2, 3) or not is_identifier(bp[0][0]):
            raise bad_syntax(form, shape, bspan or span, "each variable must be (var init [step])")
        specs.append((bp[0][0], bp[1][0], bp[2][0] if len(bp) == 3 else bp[0][0]))
    test_parts = items(parts[2][0], shape, span)
    loop = c.alias("do-loop")
    A = c.alias
    result = make_list(
        [A("begin"), Pair(A("quote"), Pair(UNSPECIFIED, NIL)), *[x for x, _ in test_parts[1:]]]
    )
    again = make_list(
        [A("begin"), *[x for x, _ in parts[3:]], make_list([loop, *[s for _, _, s in specs]])]
    )
    body = make_list([A("if"), test_parts[0][0], result, again])
    rewritten = make_list(
        [A("let"), loop, make_list([make_list([v, i]) for v, i, _ in specs]), body]
    )
    rewritten.span = span
    return c.compile(rewritten, scope, tail, span)


# --- and, or, when, unless, cond, case -------------------------------------------


def _mux(test, then, alt):
    return LiftHooks.mux(test, then, alt)


def _junction(c: Compiler, form, scope, tail, span, name: str):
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

    def run(env, k):
        while True:
            v = ns[k](env)
            if k == last:
                return v
            if type(v) is not bool and isinstance(v, RuntimeValue):
                rest = resolve(run(env, k + 1))
                return _mux(v, rest, False) if is_and else _mux(v, v, rest)
            if (v is False) == is_and:  # and stops at #f, or at a true value
                return v
            k += 1

    return lambda env: run(env, 0)


@special("and", "(and test ...)")
def _and(c: Compiler, form, scope, tail, span):
    return _junction(c, form, scope, tail, span, "and")


@special("or", "(or test ...)")
def _or(c: Compiler, form, scope, tail, span):
    return _junction(c, form, scope, tail, span, "or")


@special("when", "(when test form ...)")
def _when(c: Compiler, form, scope, tail, span):
    # (when test form ...)
    parts = items(form, _shape("when"), span)
    if len(parts) < 3:
        raise bad_syntax(form, _shape("when"), span, "no body")
    test = c.compile(parts[1][0], scope, False, parts[1][1] or span)
    return nodes.if_node(
        test, c.compile_seq(parts[2:], scope, tail, span), nodes.constant_node(UNSPECIFIED)
    )


@special("unless", "(unless test form ...)")
def _unless(c: Compiler, form, scope, tail, span):
    # (unless test form ...)
    parts = items(form, _shape("unless"), span)
    if len(parts) < 3:
        raise bad_syntax(form, _shape("unless"), span, "no body")
    test = c.compile(parts[1][0], scope, False, parts[1][1] or span)
    return nodes.if_node(
        test, nodes.constant_node(UNSPECIFIED), c.compile_seq(parts[2:], scope, tail, span)
    )


def _arrow_node(test, receiver, span, tail, rest):
    # (test => receiver): call the receiver on the test's value
    def node(env):
        t = test(env)
        if t is False:
            return rest(env)
        f = receiver(env)
        from grl.scheme.procedures import apply_procedure

        if isinstance(t, RuntimeValue) and type(t) is not bool:
            return _mux(t, apply_procedure(f, (t,)), resolve(rest(env)))
        if tail and type(f) is Closure:
            return TailCall(f, (t,))
        try:
            return apply_procedure(f, (t,))
        except nodes.SchemeError as e:
            raise nodes.locate(e, span, f) from None

    return node


@special("cond", "(cond (test expression ...) ... [(else expression ...)])")
def _cond(c: Compiler, form, scope, tail, span):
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


def _test_only(test, rest):
    # (cond (test) ...): the value of the test if true
    def node(env):
        t = test(env)
        if t is False:
            return rest(env)
        if type(t) is not bool and isinstance(t, RuntimeValue):
            return _mux(t, t, resolve(rest(env)))
        return t

    return node


@special("case", "(case key ((datum ...) expression ...) ... [(else expression ...)])")
def _case(c: Compiler, form, scope, tail, span):
    # (case key ((d ...) e ...) ... (else e ...)), with => in clauses allowed
    shape = _shape("case")
    parts = items(form, shape, span)
    if len(parts) < 2:
        raise bad_syntax(form, shape, span, "no key")
    key = c.compile(parts[1][0], scope, False, parts[1][1] or span)
    clauses = []
    default = None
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


def _case_node(key, clauses, default, tail, span):
    from grl.scheme.primitives import PRIMITIVES
    from grl.scheme.procedures import apply_procedure

    def run(arrow, body, k, env):
        if not arrow:
            return body(env)
        f = body(env)
        return TailCall(f, (k,)) if tail else apply_procedure(f, (k,))

    def node(env):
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

    def lifted(k, env):
        eqv_p = PRIMITIVES["eqv?"]
        result = resolve(run(default[0], default[1], k, env)) if default else UNSPECIFIED
        for datums, arrow, body in reversed(clauses):
            value = resolve(run(arrow, body, k, env))
            for d in reversed(datums):
                result = _mux(eqv_p(k, d), value, result)
        return result

    return node


__all__ = ["body_definitions", "BODY_REWRITES", "compile_value"]
