"""More special forms: macros, quasiquote, values, records, parameters, guard,
promises, case-lambda, include, cond-expand and import."""

from __future__ import annotations

import os

from grl.errors import SchemeError
from grl.reader.datum import NIL, UNSPECIFIED, Pair, Symbol, list_to_python, make_list
from grl.scheme import nodes
from grl.scheme.compiler import (
    Compiler,
    TopScope,
    bad_syntax,
    items,
    special,
    syntax_error,
)
from grl.scheme.dynamic import GuardEscape, GuardFrame, handlers, payload
from grl.scheme.forms import BODY_REWRITES, _shape
from grl.scheme.primitives import Parameter, fail
from grl.scheme.procedures import CaseLambda, apply_procedure, resolve
from grl.scheme.records import make_record_type
from grl.scheme.scope import (
    GlobalCell,
    Scope,
    global_cell,
    identifier_symbol,
    is_identifier,
    strip,
)
from grl.scheme.syntax_rules import make_syntax_rules
from grl.scheme.values import as_tuple

# --- macros ----------------------------------------------------------------------


def _syntax_binding(c: Compiler, form, scope, span, name: str):
    parts = items(form, _shape(name), span)
    if len(parts) != 3 or not is_identifier(parts[1][0]):
        raise bad_syntax(form, _shape(name), span)
    kw = parts[1][0]
    return kw, make_syntax_rules(c, parts[2][0], scope, identifier_symbol(kw).name,
                                 parts[2][1] or span)


@special("define-syntax", "(define-syntax keyword (syntax-rules ...))")
def _define_syntax(c: Compiler, form, scope, tail, span):
    # (define-syntax keyword transformer), at top level
    if type(scope) is not TopScope:
        raise syntax_error("define-syntax: bad syntax (not allowed here)", span)
    kw, macro = _syntax_binding(c, form, scope, span, "define-syntax")
    global_cell(c.globals, identifier_symbol(kw)).value = macro
    return nodes.constant_node(UNSPECIFIED)


def _body_define_syntax(c: Compiler, form, scope, span) -> list:
    kw, macro = _syntax_binding(c, form, scope, span, "define-syntax")
    scope.bind(kw, macro)
    return []


BODY_REWRITES["define-syntax"] = _body_define_syntax


def _let_syntax(c: Compiler, form, scope, tail, span, name: str, recursive: bool):
    shape = _shape(name)
    parts = items(form, shape, span)
    if len(parts) < 3:
        raise bad_syntax(form, shape, span)
    inner = Scope(scope, scope.frame) if type(scope) is not TopScope \
        else TopScope(scope, scope.frame)
    for b, bspan in items(parts[1][0], shape, span):
        bp = items(b, shape, bspan or span) if type(b) is Pair else []
        if len(bp) != 2 or not is_identifier(bp[0][0]):
            raise bad_syntax(form, shape, bspan or span, "each binding must be (keyword spec)")
        macro = make_syntax_rules(c, bp[1][0], inner if recursive else scope,
                                  identifier_symbol(bp[0][0]).name, bspan or span)
        inner.bind(bp[0][0], macro)
    if type(inner) is TopScope:
        return c.compile_seq(parts[2:], inner, tail, span)
    return c.compile_body(parts[2:], inner, span, shape, tail)


@special("let-syntax", "(let-syntax ((keyword (syntax-rules ...)) ...) body ...)")
def _let_syntax_form(c, form, scope, tail, span):
    return _let_syntax(c, form, scope, tail, span, "let-syntax", False)


@special("letrec-syntax", "(letrec-syntax ((keyword (syntax-rules ...)) ...) body ...)")
def _letrec_syntax_form(c, form, scope, tail, span):
    return _let_syntax(c, form, scope, tail, span, "letrec-syntax", True)


# --- quasiquote ------------------------------------------------------------------

def _qq_tag(x: object) -> str | None:
    if type(x) is Pair and is_identifier(x.car) and type(x.cdr) is Pair and x.cdr.cdr is NIL:
        name = identifier_symbol(x.car).name
        if name in ("quasiquote", "unquote", "unquote-splicing"):
            return name
    return None


@special("quasiquote", "(quasiquote template)")
def _quasiquote(c: Compiler, form, scope, tail, span):
    # (quasiquote template), nesting levels counted
    parts = items(form, _shape("quasiquote"), span)
    if len(parts) != 2:
        raise bad_syntax(form, _shape("quasiquote"), span)
    return _qq(c, parts[1][0], 1, scope, span)


def _qq(c: Compiler, x: object, depth: int, scope, span):
    tag = _qq_tag(x)
    if tag == "unquote":
        if depth == 1:
            return c.compile(x.cdr.car, scope, False, x.cdr.span or span)
        return _qq_list2(Symbol.intern("unquote"), _qq(c, x.cdr.car, depth - 1, scope, span))
    if tag == "quasiquote":
        return _qq_list2(Symbol.intern("quasiquote"), _qq(c, x.cdr.car, depth + 1, scope, span))
    if type(x) is Pair:
        head = x.car
        if _qq_tag(head) == "unquote-splicing":
            rest = _qq(c, x.cdr, depth, scope, span)
            if depth == 1:
                spliced = c.compile(head.cdr.car, scope, False, head.cdr.span or span)
                return lambda env: _append(spliced(env), rest(env), span)
            inner = _qq_list2(Symbol.intern("unquote-splicing"),
                              _qq(c, head.cdr.car, depth - 1, scope, span))
            return lambda env: Pair(inner(env), rest(env))
        car = _qq(c, head, depth, scope, span)
        cdr = _qq(c, x.cdr, depth, scope, span)
        return lambda env: Pair(car(env), cdr(env))
    if type(x) is list:
        lst = _qq(c, make_list(x), depth, scope, span)
        return lambda env: list(lst(env))
    return nodes.constant_node(strip(x))


def _qq_list2(tag: Symbol, inner):
    return lambda env: Pair(tag, Pair(inner(env), NIL))


def _append(spliced: object, rest: object, span) -> object:
    out = list_to_python(spliced)
    if out is None:
        raise fail("unquote-splicing: expected a list, got", spliced).located(span)
    return make_list(out, rest)


@special("unquote", "(unquote expression) inside a quasiquote")
def _unquote(c, form, scope, tail, span):
    raise syntax_error("unquote: bad syntax (a comma is only allowed inside a quasiquote)",
                       span)


@special("unquote-splicing", "(unquote-splicing expression) inside a quasiquote")
def _unquote_splicing(c, form, scope, tail, span):
    raise syntax_error("unquote-splicing: bad syntax (,@ is only allowed inside a "
                       "quasiquote)", span)


# --- multiple values -------------------------------------------------------------

def _destructure(formals: object, shape: str, form, span) -> tuple[list, object]:
    names = []
    p = formals
    while type(p) is Pair:
        if not is_identifier(p.car):
            raise bad_syntax(form, shape, span, "formals must be identifiers")
        names.append(p.car)
        p = p.cdr
    if p is not NIL and not is_identifier(p):
        raise bad_syntax(form, shape, span, "formals must be identifiers")
    return names, (p if p is not NIL else None)


def _split_values(vals: tuple, nreq: int, rest: bool, span) -> list:
    if len(vals) < nreq or (not rest and len(vals) != nreq):
        raise fail(f"expected {'at least ' if rest else ''}{nreq} values, got {len(vals)}"
                   ).located(span)
    out = list(vals[:nreq])
    if rest:
        out.append(make_list(vals[nreq:]))
    return out


@special("define-values", "(define-values formals expression)")
def _define_values(c: Compiler, form, scope, tail, span):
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

    def node(env):
        for cell, v in zip(cells, _split_values(as_tuple(resolve(value(env))), nreq,
                                                has_rest, span)):
            cell.value = v
        return UNSPECIFIED
    return node


def _body_define_values(c: Compiler, form, scope, span) -> list:
    # internal (define-values (a b . r) e) → (define tmp (vals e)) (define a (ref tmp 0)) ...
    shape = _shape("define-values")
    parts = items(form, shape, span)
    if len(parts) != 3:
        raise bad_syntax(form, shape, span)
    names, rest = _destructure(parts[1][0], shape, form, span)
    q = c.alias("quote")
    nreq, has_rest = len(names), rest is not None
    tmp = c.alias("values")

    def collect(producer):
        return _split_values(as_tuple(apply_procedure(producer, ())), nreq, has_rest, span)

    thunk = make_list([c.alias("lambda"), NIL, parts[2][0]])
    out = [(make_list([c.alias("define"), tmp, make_list([make_list([q, collect]), thunk])]),
            span)]
    for i, n in enumerate(names + ([rest] if rest else [])):
        ref = make_list([make_list([q, _nth]), tmp, i])
        out.append((make_list([c.alias("define"), n, ref]), span))
    return out


BODY_REWRITES["define-values"] = _body_define_values


def _nth(values: list, i: int) -> object:
    return values[i]


def _let_values(c: Compiler, form, scope, tail, span, name: str, sequential: bool):
    # (let-values (((formals) expr) ...) body ...)
    shape = _shape(name)
    parts = items(form, shape, span)
    if len(parts) < 3:
        raise bad_syntax(form, shape, span)
    inner = Scope(scope, scope.frame)
    steps = []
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

    def node(env):
        pending = []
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
def _let_values_form(c, form, scope, tail, span):
    return _let_values(c, form, scope, tail, span, "let-values", False)


@special("let*-values", "(let*-values ((formals init) ...) body ...)")
def _let_star_values_form(c, form, scope, tail, span):
    return _let_values(c, form, scope, tail, span, "let*-values", True)


# --- records ---------------------------------------------------------------------

def _record_definitions(c: Compiler, form, scope, span) -> list:
    # (define-record-type <name> (ctor field ...) pred (field accessor [modifier]) ...)
    shape = _shape("define-record-type")
    parts = items(form, shape, span)
    if len(parts) < 3:
        raise bad_syntax(form, shape, span)
    tname = parts[1][0]
    if not is_identifier(tname):
        raise bad_syntax(form, shape, span, "the type name must be an identifier")
    fields = []
    for f, fspan in parts[4:]:
        fp = [x for x, _ in items(f, shape, fspan or span)] if type(f) is Pair else [f]
        if not fp or not all(is_identifier(x) for x in fp) or len(fp) > 3:
            raise bad_syntax(form, shape, fspan or span,
                             "each field must be (field accessor [modifier])")
        fields.append(fp)
    field_names = [identifier_symbol(fp[0]).name for fp in fields]
    ctor = parts[2][0]
    if ctor is False or ctor is NIL:
        ctor_name, ctor_fields = None, []
    elif is_identifier(ctor):
        ctor_name, ctor_fields = ctor, field_names
    else:
        cp = [x for x, _ in items(ctor, shape, span)]
        if not cp or not all(is_identifier(x) for x in cp):
            raise bad_syntax(form, shape, span, "bad constructor spec")
        ctor_name, ctor_fields = cp[0], [identifier_symbol(x).name for x in cp[1:]]
        unknown = [n for n in ctor_fields if n not in field_names]
        if unknown:
            raise bad_syntax(form, shape, span, f"constructor names unknown field {unknown[0]}")
    pname = parts[3][0] if len(parts) > 3 else False
    rt = make_record_type(identifier_symbol(tname).name, field_names)
    q, d = c.alias("quote"), c.alias("define")

    def define(name, value):
        return (make_list([d, name, make_list([q, value])]), span)

    out = [define(tname, rt)]
    if ctor_name is not None:
        out.append(define(ctor_name, rt.constructor(identifier_symbol(ctor_name).name,
                                                     ctor_fields)))
    if is_identifier(pname):
        out.append(define(pname, rt.predicate(identifier_symbol(pname).name)))
    for fp in fields:
        field = identifier_symbol(fp[0]).name
        if len(fp) > 1:
            out.append(define(fp[1], rt.accessor(identifier_symbol(fp[1]).name, field)))
        if len(fp) > 2:
            out.append(define(fp[2], rt.modifier(identifier_symbol(fp[2]).name, field)))
    return out


@special("define-record-type", "(define-record-type name (constructor field ...) predicate "
                               "(field accessor [modifier]) ...)")
def _define_record_type(c: Compiler, form, scope, tail, span):
    if type(scope) is not TopScope:
        raise syntax_error("define-record-type: bad syntax (not allowed here)", span)
    return c.compile_seq(_record_definitions(c, form, scope, span), scope, False, span)


BODY_REWRITES["define-record-type"] = _record_definitions


# --- parameterize, guard, promises, case-lambda ------------------------------------

@special("parameterize", "(parameterize ((parameter value) ...) body ...)")
def _parameterize(c: Compiler, form, scope, tail, span):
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
        binds.append((c.compile(bp[0][0], scope, False, bp[0][1] or span),
                      c.compile(bp[1][0], scope, False, bp[1][1] or span)))
    body = c.compile_body(parts[2:], Scope(scope, scope.frame), span, shape, False)

    def node(env):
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
def _guard(c: Compiler, form, scope, tail, span):
    # (guard (var clause ...) body ...): clauses as in cond; if none matches, the
    # raise continues to the outer handlers (see dynamic.GuardFrame)
    shape = _shape("guard")
    parts = items(form, shape, span)
    if len(parts) < 3 or type(parts[1][0]) is not Pair or not is_identifier(parts[1][0].car):
        raise bad_syntax(form, shape, span)
    body = c.compile_body(parts[2:], Scope(scope, scope.frame), span, shape, False)
    inner = Scope(scope, scope.frame)
    var_slot = inner.new_var(parts[1][0].car).index
    clauses = [_guard_clause(c, cl, inner, cspan or span, form, shape)
               for cl, cspan in items(parts[1][0].cdr, shape, span)]

    def select(env, obj):
        env[var_slot] = obj
        for test, run in clauses:
            v = True if test is None else resolve(test(env))
            if v is not False:
                return run, v
        return None

    def node(env):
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


def _guard_clause(c: Compiler, clause, scope, span, form, shape):
    """(test → run) for one guard clause; test None for else."""
    if type(clause) is not Pair:
        raise bad_syntax(form, shape, span, "each clause must be a list")
    cp = items(clause, shape, span)
    head = cp[0][0]
    if is_identifier(head) and identifier_symbol(head).name == "else" and \
            type(scope.lookup(head)) is GlobalCell:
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


class Promise:
    """A promise of `delay`, `delay-force` or `make-promise`."""

    __slots__ = ("done", "value", "thunk")

    def __init__(self, done: bool, value: object = None, thunk=None) -> None:
        self.done = done
        self.value = value
        self.thunk = thunk

    def scheme_repr(self) -> str:
        return "#<promise>"


def force(p: object) -> object:
    """`force`, iterative for chains of delay-force (R7RS 4.2.5)."""
    if type(p) is not Promise:
        return p
    while not p.done:
        forced_into, v = p.thunk()
        if p.done:
            break
        if not forced_into:
            p.done, p.value = True, v
        elif type(v) is not Promise:
            raise fail("force: delay-force expression did not give a promise:", v)
        elif v.done:
            p.done, p.value = True, v.value
        else:
            p.thunk = v.thunk
            v.thunk = lambda: (True, p)  # share: forcing v later forces p
    return p.value


def _promise_form(c: Compiler, form, scope, span, name: str, chain: bool):
    parts = items(form, _shape(name), span)
    if len(parts) != 2:
        raise bad_syntax(form, _shape(name), span)
    expr = c.compile(parts[1][0], scope, False, parts[1][1] or span)
    return lambda env: Promise(False, thunk=lambda: (chain, resolve(expr(env))))


@special("delay", "(delay expression)")
def _delay(c, form, scope, tail, span):
    return _promise_form(c, form, scope, span, "delay", False)


@special("delay-force", "(delay-force expression)")
def _delay_force(c, form, scope, tail, span):
    return _promise_form(c, form, scope, span, "delay-force", True)


@special("case-lambda", "(case-lambda (formals body ...) ...)")
def _case_lambda(c: Compiler, form, scope, tail, span):
    # (case-lambda (formals body ...) ...)
    shape = _shape("case-lambda")
    makers = []
    for cl, cspan in items(form, shape, span)[1:]:
        cp = items(cl, shape, cspan or span) if type(cl) is Pair else []
        if len(cp) < 2:
            raise bad_syntax(form, shape, cspan or span, "each clause must be (formals body ...)")
        makers.append(c.compile_lambda(cp[0][0], cp[1:], scope, cspan or span,
                                       "case-lambda", shape))
    return lambda env: CaseLambda([m(env) for m in makers], "case-lambda")


# --- include, cond-expand, import ------------------------------------------------

def _fold_case(x: object) -> object:
    """include-ci: the data with every symbol folded to lower case."""
    if type(x) is Symbol:
        return Symbol.intern(x.name.casefold())
    if type(x) is Pair:
        p = x
        while type(p) is Pair:
            p.car = _fold_case(p.car)
            if type(p.cdr) is not Pair:
                p.cdr = _fold_case(p.cdr)
            p = p.cdr
        return x
    if type(x) is list:
        return [_fold_case(e) for e in x]
    return x


def _included_forms(c: Compiler, form, span, name: str) -> list:
    from grl.reader import read_located, read_source

    base = os.path.dirname(span.source) if span and os.path.exists(span.source) else "."
    out = []
    for f, fspan in items(form, _shape(name), span)[1:]:
        if not hasattr(f, "s"):
            raise bad_syntax(form, _shape(name), fspan or span, "file names must be strings")
        path = os.path.join(base, f.s)
        try:
            text = read_source(path)
        except OSError as e:
            from grl.scheme.conditions import error_object

            raise error_object(f"{name}: cannot read {path}: {e.strerror}", (),
                               category="file").located(fspan or span) from None
        forms = read_located(text, path)
        if name == "include-ci":
            forms = [(_fold_case(x), s) for x, s in forms]
        out.extend(forms)
    return out


@special("include", "(include \"file\" ...)")
def _include(c: Compiler, form, scope, tail, span):
    forms = _included_forms(c, form, span, "include")
    if type(scope) is TopScope:
        return c.compile_seq(forms, scope, tail, span)
    return c.compile_body(forms, Scope(scope, scope.frame), span, _shape("include"), tail)


@special("include-ci", "(include-ci \"file\" ...)")
def _include_ci(c: Compiler, form, scope, tail, span):
    forms = _included_forms(c, form, span, "include-ci")
    if type(scope) is TopScope:
        return c.compile_seq(forms, scope, tail, span)
    return c.compile_body(forms, Scope(scope, scope.frame), span, _shape("include-ci"), tail)


for _name in ("include", "include-ci"):
    BODY_REWRITES[_name] = (lambda n: lambda c, form, scope, span:
                            _included_forms(c, form, span, n))(_name)


@special("syntax-error", "(syntax-error message irritant ...)")
def _syntax_error(c: Compiler, form, scope, tail, span):
    # (syntax-error "message" form ...): reported when the expansion is compiled
    parts = items(form, _shape("syntax-error"), span)
    if len(parts) < 2 or not hasattr(parts[1][0], "s"):
        raise bad_syntax(form, _shape("syntax-error"), span)
    from grl.scheme.conditions import error_object

    raise error_object(parts[1][0].s, tuple(strip(x) for x, _ in parts[2:])).located(span)


def _feature_true(req: object) -> bool:
    from grl.scheme.primitives import PRIMITIVES

    if is_identifier(req):
        name = identifier_symbol(req).name
        feats = PRIMITIVES.get("features")
        have = {s.name for s in feats()} if feats else {"r7rs"}
        return name in have or name == "else"
    if type(req) is Pair and is_identifier(req.car):
        op = identifier_symbol(req.car).name
        args = list(req.cdr)
        if op == "and":
            return all(_feature_true(a) for a in args)
        if op == "or":
            return any(_feature_true(a) for a in args)
        if op == "not" and len(args) == 1:
            return not _feature_true(args[0])
        if op == "library" and len(args) == 1 and type(args[0]) is Pair:
            return identifier_symbol(args[0].car).name in ("scheme", "grl") \
                if is_identifier(args[0].car) else False
    return False


@special("cond-expand", "(cond-expand (feature-requirement form ...) ...)")
def _cond_expand(c: Compiler, form, scope, tail, span):
    # (cond-expand (requirement form ...) ...): chosen when compiled
    for cl, cspan in items(form, _shape("cond-expand"), span)[1:]:
        if type(cl) is not Pair:
            raise bad_syntax(form, _shape("cond-expand"), cspan or span)
        if _feature_true(cl.car):
            body = Pair(c.alias("begin"), cl.cdr, cspan or span)
            if type(scope) is not TopScope and cl.cdr is NIL:
                return nodes.constant_node(UNSPECIFIED)
            return c.compile(body, scope, tail, cspan or span)
    return nodes.constant_node(UNSPECIFIED)


@special("import", "(import import-set ...)")
def _import(c, form, scope, tail, span):
    # (import (scheme base) ...): every standard library is always present
    return nodes.constant_node(UNSPECIFIED)


__all__ = ["Promise", "force"]
