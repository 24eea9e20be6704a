"""The core special forms of R7RS chapter 4 (quote, if, set!, define, lambda, begin),
compiled to nodes, and what a body's definitions are (`body_definitions`).

Each handler starts with the form it compiles. The other forms live beside it, by
what they are: forms_binding.py (let and its kin, do), forms_conditional.py (and, or,
when, unless, cond, case), forms_syntax.py (macros, quasiquote, include, import) and
forms_derived.py (define-values, records, parameterize, guard, promises). Derived
forms that read best as a rewrite (`let*`, `do`) are rewritten into core forms whose
keywords are aliases of the global ones, so a user's local binding of `if` or `let`
cannot change them.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

from grl.reader.datum import UNSPECIFIED, Pair
from grl.scheme import nodes
from grl.scheme.compiler import (
    Compiler,
    Located,
    Macro,
    Node,
    SpecialForm,
    TopScope,
    bad_syntax,
    items,
    special,
    syntax_error,
)
from grl.scheme.primitives import fail
from grl.scheme.procedures import Frame
from grl.scheme.scope import (
    UNBOUND,
    GlobalCell,
    Identifier,
    LocalVar,
    Scope,
    frame_depth,
    global_cell,
    identifier_symbol,
    is_identifier,
    strip,
)
from grl.source import Span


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
def _quote(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (quote datum)
    parts = items(form, _shape("quote"), span)
    if len(parts) != 2:
        raise bad_syntax(form, _shape("quote"), span)
    return nodes.constant_node(strip(parts[1][0]))


@special("if", "(if test consequent [alternative])")
def _if(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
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
def _set(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (set! variable expression)
    parts = items(form, _shape("set!"), span)
    target = parts[1][0] if len(parts) == 3 else None
    if not is_identifier(target):
        raise bad_syntax(form, _shape("set!"), span)
    value = c.compile(parts[2][0], scope, False, parts[2][1] or span)
    b = scope.lookup(target)
    if type(b) is LocalVar:
        return nodes.local_set_node(frame_depth(scope.frame, b.frame), b.index, value)
    if type(b) is not GlobalCell or type(b.value) is SpecialForm or isinstance(b.value, Macro):
        raise syntax_error(
            f"set!: {identifier_symbol(target).name} is a syntactic keyword, not a variable",
            span,
        )
    cell, vspan = b, parts[1][1] or span

    def node(env: Frame) -> object:
        v = value(env)
        if cell.value is UNBOUND:
            raise fail(f"set!: unbound variable: {cell.name.name}").located(vspan)
        cell.value = v
        return UNSPECIFIED

    return node


class BodyDefinition(NamedTuple):
    """A definition in a body: the name defined and its value form, with its span (the
    value form is a `NamedLambda` for `(define (name . formals) body ...)`)."""

    name: Identifier
    value: Located


def definition_parts(c: Compiler, form: Pair, span: Span | None) -> BodyDefinition:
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
        return BodyDefinition(target, value)
    if type(target) is Pair and is_identifier(target.car):
        if len(parts) < 3:
            raise bad_syntax(form, shape, span, "empty body")
        after_define = form.cdr
        assert type(after_define) is Pair  # the form has 3 parts or more
        lam = Pair(c.alias("lambda"), Pair(target.cdr, after_define.cdr), span)
        return BodyDefinition(
            target.car, (NamedLambda(lam, identifier_symbol(target.car).name), span)
        )
    raise bad_syntax(form, shape, span)


class NamedLambda:
    """A lambda form with the name of the definition it came from (for messages)."""

    __slots__ = ("form", "name")

    def __init__(self, form: Pair, name: str) -> None:
        self.form = form
        self.name = name


def compile_value(c: Compiler, value: Located, scope: Scope, name: str, span: Span | None) -> Node:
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
def _define(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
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

    def node(env: Frame) -> object:
        cell.value = vnode(env)
        return UNSPECIFIED

    return node


@special("lambda", "(lambda formals body ...)")
def _lambda(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (lambda formals body ...)
    return _lambda_named(c, form, scope, span, "anonymous procedure")


def _lambda_named(c: Compiler, form: Pair, scope: Scope, span: Span | None, name: str) -> Node:
    parts = items(form, _shape("lambda"), span)
    if len(parts) < 3:
        raise bad_syntax(form, _shape("lambda"), span, "empty body")
    return c.compile_lambda(parts[1][0], parts[2:], scope, span, name)


@special("begin", "(begin form ...)")
def _begin(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (begin form ...): at top level its definitions are global
    parts = items(form, _shape("begin"), span)[1:]
    if type(scope) is TopScope:
        return c.compile_seq(parts, scope, tail, span)
    if not parts:
        raise bad_syntax(form, _shape("begin"), span, "empty begin in an expression")
    return c.compile_seq(parts, scope, tail, span)


def body_definitions(
    c: Compiler, x: object, scope: Scope, span: Span | None
) -> BodyDefinition | list[Located] | None:
    """What a body form defines: None (an expression), the forms to splice in its place,
    or a definition."""
    if type(x) is not Pair:
        return None
    kw = c.keyword(x.car, scope)
    if type(kw) is not SpecialForm:
        return None
    if kw.name == "begin":
        return items(x, kw.shape, x.span or span)[1:]
    if kw.name == "define":
        name, (value, vspan) = definition_parts(c, x, x.span or span)
        if type(value) is Pair and c.keyword(value.car, scope) is _special_form("lambda"):
            return BodyDefinition(name, (NamedLambda(value, identifier_symbol(name).name), vspan))
        return BodyDefinition(name, (value, vspan))
    rewrite = BODY_REWRITES.get(kw.name)
    if rewrite is not None:
        return rewrite(c, x, scope, x.span or span)
    return None


BodyRewrite = Callable[[Compiler, Pair, Scope, Span | None], list[Located]]
"""A definition form's meaning in a body: `rewrite(compiler, form, scope, span)` gives
the forms (with spans) it stands for there."""

BODY_REWRITES: dict[str, BodyRewrite] = {}
"""Definition forms other than define/begin (define-values, define-record-type,
define-syntax): name → rewrite(c, form, scope, span) giving body forms."""


__all__ = ["body_definitions", "BodyDefinition", "BODY_REWRITES", "BodyRewrite", "compile_value"]
