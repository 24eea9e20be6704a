"""The plan forms, installed into an Interpreter: define-action, action,
define-plan, plan, start, stop, running?.

`define-plan` rewrites its body into Scheme code that, when the definition is
evaluated, builds the plan's `Step` tree: each signal expression is evaluated in
Scheme's own scope, with the plan's arguments and `let` variables bound to their
registers, so the expressions mean what they say (SPEC §8.3).
"""

from __future__ import annotations

from collections.abc import Iterable

from grl.errors import LinkError
from grl.reader.datum import MString, Pair, Symbol, make_list
from grl.reader.printer import write_string
from grl.scheme import Interpreter
from grl.scheme.compiler import Compiler, FormRegistry, Node, bad_syntax, items, syntax_error
from grl.scheme.procedures import apply_procedure
from grl.scheme.scope import Alias, Scope, identifier_symbol, is_identifier
from grl.signals.lifting import as_signal, runtime_value
from grl.signals.machine import Running
from grl.signals.signal import Signal, StateElement
from grl.signals.table import SignalTable
from grl.source import Span

from . import vocabulary
from .model import Action, ActionGroup, Plan
from .syntax import PlanContext, call_of, compile_step, quote
from .vocabulary import scheme_form, steps_of

RESERVED = vocabulary.RESERVED
"""Plan form names: not usable as action or plan names."""

CLAUSES = ("initially-running?", "trigger-when", "terminate-when")


def _params(
    c: Compiler, header: object, shape: str, form: Pair, span: Span | None
) -> tuple[str, list[Symbol | Alias], list[object]]:
    """(name (arg init) ... | arg ...) → name, [arg identifiers], [init forms]."""
    if type(header) is not Pair or not is_identifier(header.car):
        raise bad_syntax(form, shape, span)
    name = identifier_symbol(header.car).name
    if name in RESERVED:
        raise syntax_error(f"{name} is a plan form and cannot name an action or plan", span)
    args: list[Symbol | Alias] = []
    inits: list[object] = []
    for spec, _ in items(header.cdr, shape, span):
        if is_identifier(spec):
            args.append(spec)
            inits.append(0)
            continue
        sp = items(spec, shape, span) if type(spec) is Pair else []
        if len(sp) != 2 or not is_identifier(sp[0][0]):
            raise bad_syntax(form, shape, span, "each argument must be name or (name initial)")
        args.append(sp[0][0])
        inits.append(sp[1][0])
    return name, args, inits


def _declared_then_defined(c: Compiler, name: str, build: Pair, span: Span | None) -> Pair:
    """`(begin (define-signal name) (define-signal name build))`: the name is bound to
    its cell before the body is built, so an action's clauses can say
    `(true-time (running? name))`, how long it has been running."""
    declare = scheme_form([c.alias("define-signal"), Symbol.intern(name)])
    define = scheme_form([c.alias("define-signal"), Symbol.intern(name), build])
    declare.span = define.span = span
    whole = scheme_form([c.alias("begin"), declare, define])
    whole.span = span
    return whole


FORMS = FormRegistry()
"""The action and plan forms; their context is a `PlanContext`."""


def install(interp: Interpreter, table: SignalTable) -> None:
    """Add the action and plan forms to `interp`."""
    behavior = interp.lookup("behavior")
    assert callable(behavior)  # grl/behaviors defines it before the plan forms
    FORMS.install(interp, PlanContext(table, behavior(False, 0).gtype))


def _register(owner: str, what: tuple, init: object) -> StateElement:
    return StateElement(
        "register",
        (),
        runtime_value(init),
        (owner, *what),
        None,
        f"{owner} {' '.join(map(str, what))}",
    )


# --- actions -----------------------------------------------------------------


def _make_action(
    ctx: PlanContext,
    name: MString | str,
    span: Span | None,
    argnames: list[str],
    inits: list[object],
    body: object,
    initially: object,
) -> ActionGroup:
    name = name.s if isinstance(name, MString) else name
    trigger = _register(name, ("trigger",), initially is not False)
    args = {a: _register(name, ("arg", a), v) for a, v in zip(argnames, inits)}
    with ctx.table.defining(name):
        clauses = apply_procedure(body, tuple(args.values()))
    assert isinstance(clauses, Pair)  # (list trigger-when terminate-when motor-vector)
    trigger_when, terminate_when, motor = clauses
    action = Action(
        name,
        trigger,
        args,
        as_signal(trigger_when),
        as_signal(terminate_when),
        as_signal(motor),
        span,
    )
    return ActionGroup(ctx.behavior_type, action)


Parts = list[tuple[object, Span | None]]
"""The elements of a form with their spans, as `items` gives them."""


def _action_parts(
    form: Pair, parts: Parts, shape: str, span: Span | None
) -> tuple[dict[str, object], object]:
    clauses: dict[str, object] = {
        "initially-running?": False,
        "trigger-when": False,
        "terminate-when": False,
    }
    rest = list(parts)
    if not rest:
        raise bad_syntax(form, shape, span, "no motor vector")
    motor = rest.pop()
    for x, s in rest:
        head = identifier_symbol(x.car).name if type(x) is Pair and is_identifier(x.car) else None
        if head is None or head not in CLAUSES:
            raise bad_syntax(
                form,
                shape,
                s or span,
                f"unknown clause {head or x!r}; expected one of {', '.join(CLAUSES)}",
            )
        cp = items(x, shape, s or span)
        if len(cp) != 2:
            raise bad_syntax(form, shape, s or span, f"{head} takes one expression")
        clauses[head] = cp[1][0]
    return clauses, motor[0]


def _action_form(
    ctx: PlanContext,
    c: Compiler,
    name_form: object,
    args: list[Symbol | Alias],
    inits: list[object],
    parts: Parts,
    form: Pair,
    shape: str,
    span: Span | None,
) -> Pair:
    clauses, motor = _action_parts(form, parts, shape, span)
    body = make_list(
        [
            c.alias("lambda"),
            make_list(args),
            scheme_form(
                [c.alias("list"), clauses["trigger-when"], clauses["terminate-when"], motor]
            ),
        ]
    )
    return call_of(
        c,
        _make_action,
        quote(c, ctx),
        name_form,
        quote(c, span),
        quote(c, [identifier_symbol(a).name for a in args]),
        scheme_form([c.alias("list"), *inits]),
        body,
        clauses["initially-running?"],
    )


@FORMS.special("define-action", "(define-action (name (arg initial) ...) clause ... motor-vector)")
def _define_action(
    ctx: PlanContext, c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None
) -> Node:
    shape = "(define-action (name (arg initial) ...) clause ... motor-vector)"
    parts = items(form, shape, span)
    if len(parts) < 3:
        raise bad_syntax(form, shape, span)
    name, args, inits = _params(c, parts[1][0], shape, form, span)
    build = _action_form(ctx, c, MString(name), args, inits, parts[2:], form, shape, span)
    return c.compile(_declared_then_defined(c, name, build, span), scope, tail, span)


@FORMS.special("action", "(action (arg initial) ... clause ... motor-vector)")
def _action(
    ctx: PlanContext, c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None
) -> Node:
    shape = "(action (arg initial) ... clause ... motor-vector)"
    parts = items(form, shape, span)[1:]
    args: list[Symbol | Alias] = []
    inits: list[object] = []
    while (
        parts
        and type(parts[0][0]) is Pair
        and is_identifier(parts[0][0].car)
        and identifier_symbol(parts[0][0].car).name not in CLAUSES
        and len(parts) > 1
    ):
        spec = items(parts[0][0], shape, span)
        if len(spec) != 2:
            break
        arg = spec[0][0]
        assert is_identifier(arg)  # the loop's test
        args.append(arg)
        inits.append(spec[1][0])
        parts = parts[1:]
    build = _action_form(
        ctx,
        c,
        call_of(c, _defining_name, quote(c, ctx.table)),
        args,
        inits,
        parts,
        form,
        shape,
        span,
    )
    return c.compile(build, scope, tail, span)


# --- plans -------------------------------------------------------------------


def _make_plan(
    ctx: PlanContext,
    name: MString | str,
    span: Span | None,
    argnames: list[str],
    inits: list[object],
    body: object,
) -> Plan:
    name = name.s if isinstance(name, MString) else name
    ctx.versions[name] = ctx.versions.get(name, 0) + 1
    trigger = _register(name, ("trigger",), False)
    args = {a: _register(name, ("arg", a), v) for a, v in zip(argnames, inits)}
    with ctx.table.defining(name):
        steps = steps_of(apply_procedure(body, tuple(args.values())))
    return Plan(name, trigger, args, steps, ctx.versions[name], span)


@FORMS.special("define-plan", "(define-plan (name (arg initial) ...) plan-form ...)")
def _define_plan(
    ctx: PlanContext, c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None
) -> Node:
    shape = "(define-plan (name (arg initial) ...) plan-form ...)"
    parts = items(form, shape, span)
    if len(parts) < 2:
        raise bad_syntax(form, shape, span)
    name, args, inits = _params(c, parts[1][0], shape, form, span)
    build = _plan_form(ctx, c, MString(name), args, inits, parts[2:], span)
    return c.compile(_declared_then_defined(c, name, build, span), scope, tail, span)


def _plan_form(
    ctx: PlanContext,
    c: Compiler,
    name_form: object,
    args: list[Symbol | Alias],
    inits: list[object],
    parts: Parts,
    span: Span | None,
) -> Pair:
    local = {identifier_symbol(a).name for a in args}
    body = make_list(
        [
            c.alias("lambda"),
            make_list(args),
            make_list(
                [c.alias("list"), *[compile_step(ctx, c, f, s or span, local) for f, s in parts]]
            ),
        ]
    )
    return call_of(
        c,
        _make_plan,
        quote(c, ctx),
        name_form,
        quote(c, span),
        quote(c, [identifier_symbol(a).name for a in args]),
        scheme_form([c.alias("list"), *inits]),
        body,
    )


@FORMS.special("plan", "(plan plan-form ...)")
def _plan(
    ctx: PlanContext, c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None
) -> Node:
    parts = items(form, "(plan plan-form ...)", span)[1:]
    return c.compile(
        _plan_form(ctx, c, call_of(c, _defining_name, quote(c, ctx.table)), [], [], parts, span),
        scope,
        tail,
        span,
    )


# --- running? and top-level start / stop ------------------------------------------


@FORMS.procedure("running?", 1, 1)
def _running(ctx: PlanContext, x: object) -> Signal:
    if isinstance(x, ActionGroup):
        return x.action.trigger
    if isinstance(x, Plan):
        return x.trigger
    from grl.signals.signal import Cell

    if isinstance(x, Cell):
        return Running(x)
    raise LinkError(f"running?: {write_string(x)} is not an action or plan")


@FORMS.special("start", "(start (name arg ...))")
def _start(
    ctx: PlanContext, c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None
) -> Node:
    parts = items(form, "(start (name arg ...))", span)
    if len(parts) != 2 or type(parts[1][0]) is not Pair or not is_identifier(parts[1][0].car):
        raise bad_syntax(form, "(start (name arg ...))", span)
    started = parts[1][0]
    assert type(started) is Pair and is_identifier(started.car)  # checked above
    target = identifier_symbol(started.car).name
    args = [x for x, _ in items(started.cdr, "(start (name arg ...))", span)]
    values = scheme_form([c.alias("list"), *args])
    return c.compile(
        call_of(
            c,
            _request,
            quote(c, ctx.table),
            quote(c, "start"),
            quote(c, target),
            values,
            quote(c, span),
        ),
        scope,
        tail,
        span,
    )


@FORMS.special("stop", "(stop name)")
def _stop(
    ctx: PlanContext, c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None
) -> Node:
    parts = items(form, "(stop name)", span)
    if len(parts) != 2 or not is_identifier(parts[1][0]):
        raise bad_syntax(form, "(stop name)", span)
    target = identifier_symbol(parts[1][0]).name
    return c.compile(
        call_of(
            c,
            _request,
            quote(c, ctx.table),
            quote(c, "stop"),
            quote(c, target),
            quote(c, []),
            quote(c, span),
        ),
        scope,
        tail,
        span,
    )


def _defining_name(table: SignalTable) -> MString:
    """The name of the definition being evaluated, for an anonymous action or plan."""
    return MString(table.defining_name())


def _request(
    table: SignalTable, what: str, target: str, values: Iterable[object], span: Span | None
) -> object:
    """A top-level (start (name arg ...)) or (stop name)."""
    return table.request(what, target, list(values), span)
