"""Macros, quasiquote and program structure: define-syntax, let-syntax,
letrec-syntax, quasiquote, include, include-ci, syntax-error, cond-expand, import."""

from __future__ import annotations

import os

from grl.reader.datum import NIL, UNSPECIFIED, MString, Pair, Symbol, list_to_python, make_list
from grl.reader.printer import write_string
from grl.scheme import nodes
from grl.scheme.compiler import (
    Compiler,
    Located,
    Macro,
    Node,
    TopScope,
    bad_syntax,
    items,
    special,
    syntax_error,
)
from grl.scheme.forms import BODY_REWRITES, BodyRewrite, _shape
from grl.scheme.primitives import fail
from grl.scheme.procedures import Frame
from grl.scheme.scope import (
    Identifier,
    Scope,
    global_cell,
    identifier_symbol,
    is_identifier,
    strip,
)
from grl.scheme.syntax_rules import make_syntax_rules
from grl.source import Span

# --- macros ----------------------------------------------------------------------


def _syntax_binding(
    c: Compiler, form: Pair, scope: Scope, span: Span | None, name: str
) -> tuple[Identifier, Macro]:
    parts = items(form, _shape(name), span)
    kw = parts[1][0] if len(parts) == 3 else None
    if not is_identifier(kw):
        raise bad_syntax(form, _shape(name), span)
    return kw, make_syntax_rules(
        c, parts[2][0], scope, identifier_symbol(kw).name, parts[2][1] or span
    )


@special("define-syntax", "(define-syntax keyword (syntax-rules ...))")
def _define_syntax(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (define-syntax keyword transformer), at top level
    if type(scope) is not TopScope:
        raise syntax_error("define-syntax: bad syntax (not allowed here)", span)
    kw, macro = _syntax_binding(c, form, scope, span, "define-syntax")
    global_cell(c.globals, identifier_symbol(kw)).value = macro
    return nodes.constant_node(UNSPECIFIED)


def _body_define_syntax(c: Compiler, form: Pair, scope: Scope, span: Span | None) -> list[Located]:
    kw, macro = _syntax_binding(c, form, scope, span, "define-syntax")
    scope.bind(kw, macro)
    return []


BODY_REWRITES["define-syntax"] = _body_define_syntax


def _let_syntax(
    c: Compiler,
    form: Pair,
    scope: Scope,
    tail: bool,
    span: Span | None,
    name: str,
    recursive: bool,
) -> Node:
    shape = _shape(name)
    parts = items(form, shape, span)
    if len(parts) < 3:
        raise bad_syntax(form, shape, span)
    inner = (
        Scope(scope, scope.frame) if type(scope) is not TopScope else TopScope(scope, scope.frame)
    )
    for b, bspan in items(parts[1][0], shape, span):
        bp = items(b, shape, bspan or span) if type(b) is Pair else []
        kw = bp[0][0] if len(bp) == 2 else None
        if not is_identifier(kw):
            raise bad_syntax(form, shape, bspan or span, "each binding must be (keyword spec)")
        macro = make_syntax_rules(
            c, bp[1][0], inner if recursive else scope, identifier_symbol(kw).name, bspan or span
        )
        inner.bind(kw, macro)
    if type(inner) is TopScope:
        return c.compile_seq(parts[2:], inner, tail, span)
    return c.compile_body(parts[2:], inner, span, shape, tail)


@special("let-syntax", "(let-syntax ((keyword (syntax-rules ...)) ...) body ...)")
def _let_syntax_form(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    return _let_syntax(c, form, scope, tail, span, "let-syntax", False)


@special("letrec-syntax", "(letrec-syntax ((keyword (syntax-rules ...)) ...) body ...)")
def _letrec_syntax_form(
    c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None
) -> Node:
    return _let_syntax(c, form, scope, tail, span, "letrec-syntax", True)


# --- quasiquote ------------------------------------------------------------------


def _qq_tag(x: object) -> tuple[str, Pair] | None:
    """For `(quasiquote t)`, `(unquote t)` or `(unquote-splicing t)`: its keyword and the
    pair that holds `t` (`t` is its car, the pair's span `t`'s); None for anything else."""
    if type(x) is Pair and is_identifier(x.car) and type(x.cdr) is Pair and x.cdr.cdr is NIL:
        name = identifier_symbol(x.car).name
        if name in ("quasiquote", "unquote", "unquote-splicing"):
            return name, x.cdr
    return None


@special("quasiquote", "(quasiquote template)")
def _quasiquote(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (quasiquote template), nesting levels counted
    parts = items(form, _shape("quasiquote"), span)
    if len(parts) != 2:
        raise bad_syntax(form, _shape("quasiquote"), span)
    return _qq(c, parts[1][0], 1, scope, span)


def _qq(c: Compiler, x: object, depth: int, scope: Scope, span: Span | None) -> Node:
    tag = _qq_tag(x)
    if tag is not None and tag[0] == "unquote":
        operand = tag[1]
        if depth == 1:
            return c.compile(operand.car, scope, False, operand.span or span)
        return _qq_list2(Symbol.intern("unquote"), _qq(c, operand.car, depth - 1, scope, span))
    if tag is not None and tag[0] == "quasiquote":
        return _qq_list2(Symbol.intern("quasiquote"), _qq(c, tag[1].car, depth + 1, scope, span))
    if type(x) is Pair:
        head = x.car
        splice = _qq_tag(head)
        if splice is not None and splice[0] == "unquote-splicing":
            operand = splice[1]
            rest = _qq(c, x.cdr, depth, scope, span)
            if depth == 1:
                spliced = c.compile(operand.car, scope, False, operand.span or span)
                return lambda env: _append(spliced(env), rest(env), span)
            inner = _qq_list2(
                Symbol.intern("unquote-splicing"), _qq(c, operand.car, depth - 1, scope, span)
            )
            return lambda env: Pair(inner(env), rest(env))
        car = _qq(c, head, depth, scope, span)
        cdr = _qq(c, x.cdr, depth, scope, span)
        return lambda env: Pair(car(env), cdr(env))
    if type(x) is list:
        return _qq_vector(c, x, depth, scope, span)
    return nodes.constant_node(strip(x))


def _qq_vector(c: Compiler, x: list[object], depth: int, scope: Scope, span: Span | None) -> Node:
    """A vector template: each element on its own (`#(unquote x)` is a vector of two
    symbols, not an unquote), `(unquote-splicing list)` ones spliced in."""
    elements: list[tuple[bool, Node]] = []  # (spliced, node)
    for e in x:
        tag = _qq_tag(e)
        if tag is not None and tag[0] == "unquote-splicing" and depth == 1:
            elements.append((True, c.compile(tag[1].car, scope, False, tag[1].span or span)))
        else:
            elements.append((False, _qq(c, e, depth, scope, span)))

    def node(env: Frame) -> object:
        out: list[object] = []
        for spliced, n in elements:
            if spliced:
                out.extend(_spliced(n(env), span))
            else:
                out.append(n(env))
        return out

    return node


def _qq_list2(tag: Symbol, inner: Node) -> Node:
    return lambda env: Pair(tag, Pair(inner(env), NIL))


def _spliced(x: object, span: Span | None) -> list[object]:
    """The elements of the value of an `unquote-splicing`, which must be a list."""
    out = list_to_python(x)
    if out is None:
        raise fail("unquote-splicing: expected a list, got", x).located(span)
    return out


def _append(spliced: object, rest: object, span: Span | None) -> object:
    return make_list(_spliced(spliced, span), rest)


@special("unquote", "(unquote expression) inside a quasiquote")
def _unquote(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    raise syntax_error("unquote: bad syntax (a comma is only allowed inside a quasiquote)", span)


@special("unquote-splicing", "(unquote-splicing expression) inside a quasiquote")
def _unquote_splicing(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    raise syntax_error(
        "unquote-splicing: bad syntax (,@ is only allowed inside a quasiquote)", span
    )


# --- include, cond-expand, import ------------------------------------------------


def _fold_case(x: object) -> object:
    """include-ci: the data with every symbol folded to lower case."""
    if type(x) is Symbol:
        return Symbol.intern(x.name.casefold())
    if type(x) is Pair:
        p: object = x
        while type(p) is Pair:
            p.car = _fold_case(p.car)
            if type(p.cdr) is not Pair:
                p.cdr = _fold_case(p.cdr)
            p = p.cdr
        return x
    if type(x) is list:
        return [_fold_case(e) for e in x]
    return x


def _included_forms(c: Compiler, form: Pair, span: Span | None, name: str) -> list[Located]:
    from grl.reader import read_located, read_source

    base = os.path.dirname(span.source) if span and os.path.exists(span.source) else "."
    out: list[Located] = []
    for f, fspan in items(form, _shape(name), span)[1:]:
        if type(f) is not MString:
            raise bad_syntax(form, _shape(name), fspan or span, "file names must be strings")
        path = os.path.join(base, f.s)
        try:
            text = read_source(path)
        except OSError as e:
            from grl.scheme.conditions import error_object

            raise error_object(
                f"{name}: cannot read {path}: {e.strerror}", (), category="file"
            ).located(fspan or span) from None
        forms = read_located(text, path)
        if name == "include-ci":
            forms = [(_fold_case(x), s) for x, s in forms]
        out.extend(forms)
    return out


@special("include", '(include "file" ...)')
def _include(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    forms = _included_forms(c, form, span, "include")
    if type(scope) is TopScope:
        return c.compile_seq(forms, scope, tail, span)
    return c.compile_body(forms, Scope(scope, scope.frame), span, _shape("include"), tail)


@special("include-ci", '(include-ci "file" ...)')
def _include_ci(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    forms = _included_forms(c, form, span, "include-ci")
    if type(scope) is TopScope:
        return c.compile_seq(forms, scope, tail, span)
    return c.compile_body(forms, Scope(scope, scope.frame), span, _shape("include-ci"), tail)


def _body_include(name: str) -> BodyRewrite:
    def rewrite(c: Compiler, form: Pair, scope: Scope, span: Span | None) -> list[Located]:
        return _included_forms(c, form, span, name)

    return rewrite


for _name in ("include", "include-ci"):
    BODY_REWRITES[_name] = _body_include(_name)


@special("syntax-error", "(syntax-error message irritant ...)")
def _syntax_error(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (syntax-error "message" form ...): reported when the expansion is compiled
    parts = items(form, _shape("syntax-error"), span)
    message = parts[1][0] if len(parts) >= 2 else None
    if type(message) is not MString:
        raise bad_syntax(form, _shape("syntax-error"), span)
    from grl.scheme.conditions import error_object

    raise error_object(message.s, tuple(strip(x) for x, _ in parts[2:])).located(span)


def _feature_true(req: object, form: Pair, span: Span | None) -> bool:
    """Does this Scheme have the feature requirement `req` of the cond-expand `form`?"""
    from grl.scheme.primitives import PRIMITIVES

    if is_identifier(req):
        name = identifier_symbol(req).name
        feats = PRIMITIVES.get("features")
        have = {s.name for s in feats()} if feats else {"r7rs"}
        return name in have or name == "else"
    if type(req) is Pair and is_identifier(req.car):
        op = identifier_symbol(req.car).name
        args = list_to_python(req.cdr)
        if args is None:
            shape = _shape("cond-expand")
            why = f"the requirement {write_string(strip(req))} is not a proper list"
            raise bad_syntax(form, shape, span, why)
        if op == "and":
            return all(_feature_true(a, form, span) for a in args)
        if op == "or":
            return any(_feature_true(a, form, span) for a in args)
        if op == "not" and len(args) == 1:
            return not _feature_true(args[0], form, span)
        if op == "library" and len(args) == 1 and type(args[0]) is Pair:
            return (
                identifier_symbol(args[0].car).name in ("scheme", "grl")
                if is_identifier(args[0].car)
                else False
            )
    return False


@special("cond-expand", "(cond-expand (feature-requirement form ...) ...)")
def _cond_expand(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (cond-expand (requirement form ...) ...): chosen when compiled
    for cl, cspan in items(form, _shape("cond-expand"), span)[1:]:
        if type(cl) is not Pair:
            raise bad_syntax(form, _shape("cond-expand"), cspan or span)
        if _feature_true(cl.car, form, cspan or span):
            body = Pair(c.alias("begin"), cl.cdr, cspan or span)
            if type(scope) is not TopScope and cl.cdr is NIL:
                return nodes.constant_node(UNSPECIFIED)
            return c.compile(body, scope, tail, cspan or span)
    return nodes.constant_node(UNSPECIFIED)


@special("import", "(import import-set ...)")
def _import(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    # (import (scheme base) ...): every standard library is always present
    return nodes.constant_node(UNSPECIFIED)
