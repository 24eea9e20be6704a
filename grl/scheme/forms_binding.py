"""The binding constructs and iteration of R7RS chapter 4 (4.2.2, 4.2.4): let, named
let, let*, letrec, letrec* and do, compiled to nodes.

`let*` and `do` are rewritten into core forms whose keywords are aliases of the
global ones (forms.py), so a user's local binding of `let` or `if` cannot change them.
"""

from __future__ import annotations

from grl.reader.datum import NIL, UNSPECIFIED, Pair, make_list
from grl.scheme.compiler import Compiler, Located, Node, bad_syntax, items, special
from grl.scheme.forms import _shape, compile_value
from grl.scheme.procedures import Frame, TailCall, run_closure
from grl.scheme.scope import Identifier, Scope, identifier_symbol, is_identifier
from grl.source import Span


def _bindings(
    form: Pair, bindings: object, shape: str, span: Span | None
) -> list[tuple[Identifier, Located]]:
    """The ((variable init) ...) of a let, each as (variable, (init, span))."""
    out = []
    # errors point at the whole form: "let: bad syntax ... in (let ((x)) x)"
    for b, _ in items(bindings, shape, span):
        parts = items(b, shape, span) if type(b) is Pair else []
        var = parts[0][0] if len(parts) == 2 else None
        if not is_identifier(var):
            raise bad_syntax(form, shape, span, "each binding must be (variable init)")
        out.append((var, parts[1]))
    return out


@special("let", "(let ((variable init) ...) body ...) or (let name ((variable init) ...) body ...)")
def _let(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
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
    seen: set[Identifier] = set()
    slots = []
    for v, _ in binds:
        if v in seen:
            raise bad_syntax(form, shape, span, f"duplicate variable {identifier_symbol(v).name}")
        seen.add(v)
        slots.append(inner.new_var(v).index)
    body = c.compile_body(parts[2:], inner, span, shape, tail)
    return _assign_then(slots, inits, body, parallel=True)


def _assign_then(slots: list[int], inits: list[Node], body: Node, parallel: bool) -> Node:
    """Set each slot to its init's value, all computed first (`parallel`, let) or one
    after the other (let*, letrec), then run the body."""
    if len(slots) == 1:
        (i0,), (n0,) = slots, inits

        def node1(env: Frame) -> object:
            env[i0] = n0(env)
            return body(env)

        return node1
    pairs = tuple(zip(slots, inits))
    if parallel:

        def node(env: Frame) -> object:
            vals = [n(env) for _, n in pairs]
            for (i, _), v in zip(pairs, vals):
                env[i] = v
            return body(env)

        return node

    def seq(env: Frame) -> object:
        for i, n in pairs:
            env[i] = n(env)
        return body(env)

    return seq


def _named_let(
    c: Compiler, form: Pair, parts: list[Located], scope: Scope, tail: bool, span: Span | None
) -> Node:
    # (let name ((v init) ...) body ...)
    shape = _shape("let")
    if len(parts) < 4:
        raise bad_syntax(form, shape, span, "empty body")
    name = parts[1][0]
    assert is_identifier(name)  # _let tested it
    binds = _bindings(form, parts[2][0], shape, span)
    inits = [c.compile(x, scope, False, s or span) for _, (x, s) in binds]
    inner = Scope(scope, scope.frame)
    loop_var = inner.new_var(name)
    params = make_list([v for v, _ in binds])
    make = c.compile_lambda(params, parts[3:], inner, span, identifier_symbol(name).name, shape)
    slot = loop_var.index

    def node(env: Frame) -> object:
        f = make(env)
        env[slot] = f
        args = tuple(i(env) for i in inits)
        if tail:
            return TailCall(f, args)
        return run_closure(f, args)

    return node


@special("let*", "(let* ((variable init) ...) body ...)")
def _let_star(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (let* ((v init) ...) body ...): each init sees the variables before it
    shape = _shape("let*")
    parts = items(form, shape, span)
    if len(parts) < 3:
        raise bad_syntax(form, shape, span, "too few parts")
    binds = _bindings(form, parts[1][0], shape, span)
    inner = scope
    slots: list[int] = []
    inits: list[Node] = []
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


def _letrec(
    c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None, name: str
) -> Node:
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
def _letrec_form(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    return _letrec(c, form, scope, tail, span, "letrec")


@special("letrec*", "(letrec* ((variable init) ...) body ...)")
def _letrec_star(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    return _letrec(c, form, scope, tail, span, "letrec*")


@special("do", "(do ((variable init [step]) ...) (test expression ...) command ...)")
def _do(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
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
    rewritten = Pair(
        A("let"), make_list([loop, make_list([make_list([v, i]) for v, i, _ in specs]), body])
    )
    rewritten.span = span
    return c.compile(rewritten, scope, tail, span)
