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

from grl.reader.datum import UNSPECIFIED, Pair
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


__all__ = ["body_definitions", "BODY_REWRITES", "compile_value"]
