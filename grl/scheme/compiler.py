"""The closure compiler: Scheme data to `node(env)` closures, analysed once.

`Compiler.compile(x, scope, tail, span)` checks the shape of `x`, expands macros,
resolves every variable to a frame slot or a global cell, and returns a node. The
special forms live in `SPECIAL_FORMS` (filled by forms*.py with `@special`); the
interpreter binds them as `SpecialForm` values of global cells, so a program may
shadow or redefine them like any other name.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, NamedTuple, TypeVar

from grl.errors import SchemeError
from grl.reader.datum import NIL, Pair, Symbol
from grl.reader.printer import write_string
from grl.scheme import nodes
from grl.scheme.conditions import error_object
from grl.scheme.primitives import PRIMITIVES, named
from grl.scheme.procedures import Closure, Frame, Node
from grl.scheme.scope import (
    UNASSIGNED,
    Alias,
    FrameInfo,
    GlobalCell,
    Identifier,
    LocalVar,
    Scope,
    frame_depth,
    identifier_symbol,
    is_identifier,
    strip,
)
from grl.source import Span

if TYPE_CHECKING:
    from grl.scheme.interpreter import Interpreter

Located = tuple[object, Span | None]
"""A part of a form and its span (None where the reader recorded none): what `items`
gives, and what a body is a list of."""

Handler = Callable[["Compiler", Pair, Scope, bool, Span | None], Node]
"""The handler of a special form: `handler(compiler, form, scope, tail, span)` checks the
form's shape and returns its node; `tail` says the form is in tail position, `span` is
the form's location (or its nearest enclosing one's)."""

ContextHandler = Callable[..., Node]
"""A `FormRegistry` handler: a `Handler` with the registry's context first."""

H = TypeVar("H", bound=ContextHandler)
P = TypeVar("P", bound=Callable[..., object])


class SpecialForm:
    """A syntactic keyword compiled by a Python handler."""

    __slots__ = ("name", "handler", "shape")

    def __init__(self, name: str, handler: Handler, shape: str) -> None:
        self.name = name
        self.handler = handler
        self.shape = shape

    def scheme_repr(self) -> str:
        return f"#<syntax {self.name}>"


SPECIAL_FORMS: dict[str, SpecialForm] = {}


def special(name: str, shape: str) -> Callable[[Handler], Handler]:
    """Register the handler of a special form; `shape` is its syntax for messages."""

    def register(fn: Handler) -> Handler:
        SPECIAL_FORMS[name] = SpecialForm(name, fn, shape)
        return fn

    return register


class FormRegistry:
    """The special forms and procedures of a library outside the core Scheme (the signal
    forms, the plan forms), declared at module level and bound to an interpreter at
    install time.

    A library makes one registry, declares module-level handlers on it with
    `@forms.special(name, shape)` (called `handler(context, compiler, form, scope, tail,
    span)`) and `@forms.procedure(name, lo, hi)` (called `fn(context, *args)`), and
    installs them with `forms.install(interp, context)`: the context, what the handlers
    need (a signal table, the interpreter, ...), reaches them as an argument instead of
    through a closure made by the install function."""

    def __init__(self) -> None:
        self._forms: list[tuple[str, str, ContextHandler]] = []
        self._procedures: list[tuple[str, int, int | None, Callable[..., object]]] = []

    def special(self, name: str, shape: str) -> Callable[[H], H]:
        """Declare the handler of the special form `name`; `shape` is its syntax."""

        def register(handler: H) -> H:
            self._forms.append((name, shape, handler))
            return handler

        return register

    def procedure(self, name: str, lo: int, hi: int | None) -> Callable[[P], P]:
        """Declare the procedure `name` taking `lo` to `hi` arguments (None: any more)."""

        def register(fn: P) -> P:
            self._procedures.append((name, lo, hi, fn))
            return fn

        return register

    def install(self, interp: Interpreter, context: object) -> None:
        """Define every declared form and procedure in `interp`, bound to `context`."""
        for name, shape, handler in self._forms:
            interp.define(name, SpecialForm(name, _bound_handler(handler, context), shape))
        for name, lo, hi, fn in self._procedures:
            interp.define(name, named(_bound_procedure(fn, context), name, lo, hi))


def _bound_handler(handler: ContextHandler, context: object) -> Handler:
    def compile_form(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
        return handler(context, c, form, scope, tail, span)

    return compile_form


def _bound_procedure(fn: Callable[..., object], context: object) -> Callable[..., object]:
    def call(*args: object) -> object:
        return fn(context, *args)

    return call


class Macro:
    """Base class of macros: `expand(form, use_scope, compiler)` returns a form."""

    name = "macro"

    def expand(self, form: Pair, use_scope: Scope, compiler: Compiler) -> object:
        raise NotImplementedError

    def scheme_repr(self) -> str:
        return f"#<macro {self.name}>"


class BodyStep(NamedTuple):
    """One form of a body: an expression (`var` None) or the value of an internal
    definition of `var`."""

    var: LocalVar | None
    form: object
    span: Span | None


class TopScope(Scope):
    """The scope of one top-level form: its `define`s are global definitions."""

    __slots__ = ()


def syntax_error(message: str, span: Span | None) -> SchemeError:
    e = error_object(message)
    e.span = span
    return e


def bad_syntax(form: object, shape: str, span: Span | None, why: str = "") -> SchemeError:
    name = shape[1:].split()[0].rstrip(")") if shape.startswith("(") else shape
    detail = f": {why}" if why else ""
    return syntax_error(
        f"{name}: bad syntax{detail} in {write_string(strip(form))} (expected {shape})", span
    )


def items(form: object, shape: str, span: Span | None) -> list[Located]:
    """The elements of a proper list with their spans; bad syntax otherwise."""
    out: list[Located] = []
    p = form
    while type(p) is Pair:
        out.append((p.car, p.car_span or (p.car.span if type(p.car) is Pair else None)))
        p = p.cdr
    if p is not NIL:
        raise bad_syntax(form, shape, span, "not a proper list")
    return out


class Compiler:
    """Compiles data to nodes against one global environment."""

    def __init__(self, globals: dict[Symbol, GlobalCell]) -> None:
        self.globals = globals
        self.global_scope = Scope(None, None, globals)

    # --- entry points ------------------------------------------------------------

    def compile_toplevel(self, x: object, span: Span | None) -> tuple[Node, FrameInfo]:
        """A node and its frame size for one top-level form."""
        frame = FrameInfo(None)
        scope = TopScope(self.global_scope, frame)
        # Not in tail position: the call a top-level form makes then shows in backtraces
        # (its own loop still runs in constant space on the callee's trampoline).
        node = self.compile(x, scope, False, span)
        return node, frame

    def compile(self, x: object, scope: Scope, tail: bool, span: Span | None) -> Node:
        if type(x) is Symbol or type(x) is Alias:
            return self.compile_ref(x, scope, span)
        if type(x) is Pair:
            span = x.span or span
            head = x.car
            if is_identifier(head):
                b = scope.lookup(head)
                syn = b.value if type(b) is GlobalCell else b
                if type(syn) is SpecialForm:
                    return syn.handler(self, x, scope, tail, span)
                if isinstance(syn, Macro):
                    return self.compile(self.expand(syn, x, scope, span), scope, tail, span)
            return self.compile_call(x, scope, tail, span)
        if x is NIL:
            raise syntax_error("bad syntax: () is not an expression (quote it: '())", span)
        return nodes.constant_node(x)

    def expand(self, macro: Macro, form: Pair, scope: Scope, span: Span | None) -> object:
        out = macro.expand(form, scope, self)
        if type(out) is Pair and out.span is None:
            out.span = span
        return out

    def compile_ref(self, ident: Identifier, scope: Scope, span: Span | None) -> Node:
        b = scope.lookup(ident)
        if type(b) is LocalVar:
            depth = frame_depth(scope.frame, b.frame)
            return nodes.local_ref_node(depth, b.index, b.name.name, b.checked, span)
        if type(b) is GlobalCell:
            if type(b.value) is SpecialForm or isinstance(b.value, Macro):
                raise syntax_error(
                    f"{b.name.name}: bad syntax (a syntactic keyword is not a variable)", span
                )
            return nodes.global_ref_node(b, span, self.globals)
        raise syntax_error(
            f"{identifier_symbol(ident).name}: bad syntax (a syntactic keyword is not a variable)",
            span,
        )

    def compile_call(self, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
        parts = items(form, "(procedure argument ...)", span)
        head, hspan = parts[0]
        inline = None
        if is_identifier(head) and type(b := scope.lookup(head)) is GlobalCell:
            op = nodes.ArgSpec("G", b)
            prim = PRIMITIVES.get(b.name.name)
            if b.name.name in nodes.INLINE_OPS and prim is not None and b.value is prim:
                arity = 2 if b.name.name in nodes.BINARY_OPS else 1
                if len(parts) - 1 == arity:
                    inline = (b.name.name, prim)
        else:
            op = self.arg_spec(head, scope, hspan or span)
            if op.kind == "K":
                op = nodes.ArgSpec("N", nodes.constant_node(op.value))
        args = [self.arg_spec(a, scope, s or span) for a, s in parts[1:]]
        return nodes.call_node(op, args, span, tail, inline, self.globals)

    def arg_spec(self, x: object, scope: Scope, span: Span | None) -> nodes.ArgSpec:
        """How a call gets argument `x`: a frame slot, a constant, or a node."""
        if is_identifier(x):
            b = scope.lookup(x)
            if type(b) is LocalVar and not b.checked:
                if b.frame is scope.frame:
                    return nodes.ArgSpec("L", b.index)
                if scope.frame is not None and b.frame is scope.frame.parent:
                    return nodes.ArgSpec("U", b.index)
        elif type(x) is not Pair and x is not NIL and type(x) is not Alias:
            return nodes.ArgSpec("K", x)
        return nodes.ArgSpec("N", self.compile(x, scope, False, span))

    def compile_seq(
        self, forms: list[Located], scope: Scope, tail: bool, span: Span | None
    ) -> Node:
        last = len(forms) - 1
        return nodes.sequence_node(
            [
                self.compile(x, scope, tail and i == last, s or span)
                for i, (x, s) in enumerate(forms)
            ]
        )

    # --- lambda and bodies -------------------------------------------------------

    def compile_lambda(
        self,
        params: object,
        body: list[Located],
        scope: Scope,
        span: Span | None,
        name: str,
        shape: str = "(lambda formals body ...)",
    ) -> Callable[[Frame], Closure]:
        """A node that makes a Closure; `body` is a list of (form, span)."""
        frame = FrameInfo(scope.frame)
        inner = Scope(scope, frame)
        nreq, rest = self.bind_formals(params, inner, shape, span)
        body_node = self.compile_body(body, inner, span, shape)
        pad: list[object] = [UNASSIGNED] * (frame.size - 1 - nreq - (1 if rest else 0))

        def node(env: Frame) -> Closure:
            return Closure(body_node, nreq, rest, pad, env, name)

        return node

    def bind_formals(
        self, params: object, scope: Scope, shape: str, span: Span | None
    ) -> tuple[int, bool]:
        nreq = 0
        seen: set[object] = set()
        p = params
        while type(p) is Pair:
            if not is_identifier(p.car) or p.car in seen:
                why = "duplicate parameter" if p.car in seen else "parameters must be identifiers"
                raise bad_syntax(params, shape, span, why)
            seen.add(p.car)
            scope.new_var(p.car)
            nreq += 1
            p = p.cdr
        if p is NIL:
            return nreq, False
        if not is_identifier(p):
            raise bad_syntax(params, shape, span, "parameters must be identifiers")
        scope.new_var(p)
        return nreq, True

    def compile_body(
        self, body: list[Located], scope: Scope, span: Span | None, shape: str, tail: bool = True
    ) -> Node:
        """A lambda/let body: internal definitions (as letrec*), then expressions."""
        from grl.scheme.forms import compile_value

        if not body:
            raise bad_syntax(NIL, shape, span, "empty body")
        steps = self.scan_body(body, scope)
        if not any(step.var is None for step in steps):
            raise syntax_error("bad syntax: a body must end with an expression", span)
        out = []
        last = len(steps) - 1
        for i, (var, x, s) in enumerate(steps):
            if var is not None:
                value = compile_value(self, (x, s), scope, var.name.name, span)
                out.append(nodes.local_set_node(0, var.index, value))
            else:
                out.append(self.compile(x, scope, tail and i == last, s or span))
        return nodes.sequence_node(out)

    def scan_body(self, body: list[Located], scope: Scope) -> list[BodyStep]:
        """Expand body forms far enough to find definitions; bind them in `scope`."""
        from grl.scheme.forms import BodyDefinition, body_definitions

        steps: list[BodyStep] = []
        queue = list(body)
        while queue:
            x, s = queue.pop(0)
            x = self.expand_head(x, scope, s)
            found = body_definitions(self, x, scope, s)
            if found is None:
                steps.append(BodyStep(None, x, s))
            elif isinstance(found, BodyDefinition):
                var = scope.vars.get(found.name)
                if type(var) is not LocalVar:
                    var = scope.new_var(found.name, checked=True)
                steps.append(BodyStep(var, *found.value))
            else:  # a splice: (begin ...), or forms a definition form rewrote into
                queue[0:0] = found
        return steps

    def expand_head(self, x: object, scope: Scope, span: Span | None) -> object:
        """Expand `x` while it is a macro use."""
        while type(x) is Pair and is_identifier(x.car):
            b = scope.lookup(x.car)
            syn = b.value if type(b) is GlobalCell else b
            if not isinstance(syn, Macro):
                return x
            x = self.expand(syn, x, scope, x.span or span)
        return x

    def keyword(self, x: object, scope: Scope) -> SpecialForm | Macro | None:
        """The special form or macro `x` names in `scope`, or None."""
        if not is_identifier(x):
            return None
        b = scope.lookup(x)
        syn = b.value if type(b) is GlobalCell else b
        return syn if isinstance(syn, (SpecialForm, Macro)) else None

    def alias(self, name: str) -> Alias:
        """An identifier for a global name that user bindings cannot shadow."""
        return Alias(Symbol.intern(name), self.global_scope)


__all__ = [
    "Compiler",
    "Handler",
    "Located",
    "Node",
    "SpecialForm",
    "FormRegistry",
    "Macro",
    "special",
    "SPECIAL_FORMS",
    "bad_syntax",
    "syntax_error",
    "items",
    "TopScope",
]
