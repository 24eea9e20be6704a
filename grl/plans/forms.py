"""The plan forms, installed into an Interpreter: define-action, action,
define-plan, plan, start, stop, running?.

`define-plan` rewrites its body into Scheme code that, when the definition is
evaluated, builds the plan's `Step` tree: each signal expression is evaluated in
Scheme's own scope, with the plan's arguments and `let` variables bound to their
registers, so the expressions mean what they say (SPEC §8.3).
"""

from __future__ import annotations

from grl.errors import LinkError
from grl.reader.datum import NIL, MString, Pair, Symbol, make_list
from grl.reader.printer import write_string
from grl.scheme import Interpreter
from grl.scheme.compiler import Compiler, FormRegistry, bad_syntax, items, syntax_error
from grl.scheme.procedures import apply_procedure
from grl.scheme.scope import identifier_symbol, is_identifier
from grl.signals.lifting import as_signal, runtime_value
from grl.signals.machine import Running
from grl.signals.signal import Signal, StateElement
from grl.signals.table import SignalTable

from .model import Action, ActionGroup, Plan, Step

RESERVED = {
    "scheme",
    "start",
    "stop",
    "wait-action",
    "sleep",
    "wait",
    "set!",
    "begin",
    "while",
    "if",
    "when",
    "unless",
    "let",
    "let*",
}
"""Plan form names: not usable as action or plan names."""

CLAUSES = ("initially-running?", "trigger-when", "terminate-when")


def _q(c: Compiler, value: object) -> Pair:
    """(quote value): a Python object embedded in generated Scheme code."""
    return make_list([c.alias("quote"), value])


def _call(c: Compiler, fn, *args: object) -> Pair:
    return make_list([_q(c, fn), *args])


def _params(c: Compiler, header: object, shape: str, form, span) -> tuple[str, list, list]:
    """(name (arg init) ... | arg ...) → name, [arg identifiers], [init forms]."""
    if type(header) is not Pair or not is_identifier(header.car):
        raise bad_syntax(form, shape, span)
    name = identifier_symbol(header.car).name
    if name in RESERVED:
        raise syntax_error(f"{name} is a plan form and cannot name an action or plan", span)
    args, inits = [], []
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


def _declared_then_defined(c, name: str, build, span):
    """`(begin (define-signal name) (define-signal name build))`: the name is bound to
    its cell before the body is built, so an action's clauses can say
    `(true-time (running? name))`, how long it has been running."""
    declare = make_list([c.alias("define-signal"), Symbol.intern(name)])
    define = make_list([c.alias("define-signal"), Symbol.intern(name), build])
    declare.span = define.span = span
    whole = make_list([c.alias("begin"), declare, define])
    whole.span = span
    return whole


FORMS = FormRegistry()
"""The action and plan forms; their context is a `_Plans`."""


class _Plans:
    """What the plan forms work on: the signal table, the behavior group type (an action
    is a behavior), and each plan name's number of definitions so far."""

    __slots__ = ("table", "behavior_type", "versions")

    def __init__(self, table: SignalTable, behavior_type: object) -> None:
        self.table = table
        self.behavior_type = behavior_type
        self.versions: dict[str, int] = {}


def install(interp: Interpreter, table: SignalTable) -> None:
    """Add the action and plan forms to `interp`."""
    FORMS.install(interp, _Plans(table, interp.lookup("behavior")(False, 0).gtype))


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
    ctx: _Plans, name: object, span, argnames: list, inits: list, body, initially: object
):
    name = name.s if isinstance(name, MString) else name
    trigger = _register(name, ("trigger",), initially is not False)
    args = {a: _register(name, ("arg", a), v) for a, v in zip(argnames, inits)}
    with ctx.table.defining(name):
        trigger_when, terminate_when, motor = apply_procedure(body, tuple(args.values()))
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


def _action_parts(form, parts, shape, span) -> tuple:
    clauses = {"initially-running?": False, "trigger-when": False, "terminate-when": False}
    rest = list(parts)
    if not rest:
        raise bad_syntax(form, shape, span, "no motor vector")
    motor = rest.pop()
    for x, s in rest:
        head = identifier_symbol(x.car).name if type(x) is Pair and is_identifier(x.car) else None
        if head not in CLAUSES:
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


def _action_form(ctx: _Plans, c: Compiler, name_form, args, inits, parts, form, shape, span):
    clauses, motor = _action_parts(form, parts, shape, span)
    body = make_list(
        [
            c.alias("lambda"),
            make_list(args),
            make_list([c.alias("list"), clauses["trigger-when"], clauses["terminate-when"], motor]),
        ]
    )
    return _call(
        c,
        _make_action,
        _q(c, ctx),
        name_form,
        _q(c, span),
        _q(c, [identifier_symbol(a).name for a in args]),
        make_list([c.alias("list"), *inits]),
        body,
        clauses["initially-running?"],
    )


@FORMS.special("define-action", "(define-action (name (arg initial) ...) clause ... motor-vector)")
def _define_action(ctx: _Plans, c, form, scope, tail, span):
    shape = "(define-action (name (arg initial) ...) clause ... motor-vector)"
    parts = items(form, shape, span)
    if len(parts) < 3:
        raise bad_syntax(form, shape, span)
    name, args, inits = _params(c, parts[1][0], shape, form, span)
    build = _action_form(ctx, c, MString(name), args, inits, parts[2:], form, shape, span)
    return c.compile(_declared_then_defined(c, name, build, span), scope, tail, span)


@FORMS.special("action", "(action (arg initial) ... clause ... motor-vector)")
def _action(ctx: _Plans, c, form, scope, tail, span):
    shape = "(action (arg initial) ... clause ... motor-vector)"
    parts = items(form, shape, span)[1:]
    args, inits = [], []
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
        args.append(spec[0][0])
        inits.append(spec[1][0])
        parts = parts[1:]
    build = _action_form(
        ctx,
        c,
        _call(c, _defining_name, _q(c, ctx.table)),
        args,
        inits,
        parts,
        form,
        shape,
        span,
    )
    return c.compile(build, scope, tail, span)


# --- plans -------------------------------------------------------------------


def _make_plan(ctx: _Plans, name: object, span, argnames: list, inits: list, body) -> Plan:
    name = name.s if isinstance(name, MString) else name
    ctx.versions[name] = ctx.versions.get(name, 0) + 1
    trigger = _register(name, ("trigger",), False)
    args = {a: _register(name, ("arg", a), v) for a, v in zip(argnames, inits)}
    with ctx.table.defining(name):
        steps = list(apply_procedure(body, tuple(args.values())))
    return Plan(name, trigger, args, steps, ctx.versions[name], span)


def _step(
    kind: str, span, target: object, exprs: object, body: object = NIL, alt: object = NIL
) -> Step:
    kind = kind.s if isinstance(kind, MString) else kind
    values = [x if kind == "scheme" else as_signal(x) for x in exprs]
    return Step(
        kind,
        span,
        target if not isinstance(target, MString) else target.s,
        values,
        list(body),
        list(alt),
    )


def _let_step(ctx: _Plans, kind: object, span, names: list, inits: object, body) -> Step:
    kind = kind.s if isinstance(kind, MString) else kind
    regs = [StateElement("register", (), 0, ctx.table.state_key(), span, n) for n in names]
    steps = list(apply_procedure(body, tuple(regs)))
    return Step(kind, span, None, [as_signal(x) for x in inits], steps, [], regs)


def _sleep_step(ctx: _Plans, span, ms: object) -> Step:
    deadline = StateElement("register", (), 0.0, ctx.table.state_key(), span, "sleep deadline")
    return Step("sleep", span, None, [as_signal(ms)], [], [], [deadline])


def _compile_step(ctx: _Plans, c: Compiler, x: object, span, local: set) -> Pair:
    """Scheme code that builds the Step for plan form `x`."""
    span = x.span if type(x) is Pair and x.span else span
    if type(x) is not Pair or not is_identifier(x.car):
        raise syntax_error(
            f"plan form expected, got {write_string(x)}: a plan body is "
            "made of calls of actions and plans and the plan forms",
            span,
        )
    head = identifier_symbol(x.car).name
    parts = items(x, "(plan-form ...)", span)
    args = [p for p, _ in parts[1:]]
    L = c.alias("list")

    def steps(forms) -> Pair:
        return make_list([L, *[_compile_step(ctx, c, f, span, local) for f in forms]])

    def mk(kind, target, exprs, body=(), alt=()):
        return _call(
            c,
            _step,
            MString(kind),
            _q(c, span),
            target,
            make_list([L, *exprs]),
            steps(body),
            steps(alt),
        )

    def need(n: int, what: str) -> None:
        if len(args) != n:
            raise syntax_error(f"{head}: bad syntax in plan (expected {what})", span)

    if head == "scheme":
        thunk = make_list([c.alias("lambda"), NIL, *args])
        return mk("scheme", False, [thunk])
    if head in ("start", "stop", "wait-action"):
        need(1, f"({head} {'(name arg ...)' if head == 'start' else 'name'})")
        target = args[0]
        if head == "start":
            if type(target) is not Pair or not is_identifier(target.car):
                raise syntax_error(
                    "start: bad syntax in plan (expected (start (name arg ...)))", span
                )
            return mk("start", MString(identifier_symbol(target.car).name), list(target.cdr))
        if not is_identifier(target):
            raise syntax_error(f"{head}: expected the name of an action or plan", span)
        return mk(head, MString(identifier_symbol(target).name), [])
    if head in ("sleep", "wait"):
        need(1, f"({head} expression)")
        if head == "sleep":
            return _call(c, _sleep_step, _q(c, ctx), _q(c, span), args[0])
        return mk("wait", False, [args[0]])
    if head == "set!":
        need(2, "(set! register expression)")
        if not is_identifier(args[0]):
            raise syntax_error("set!: the target must be a register name", span)
        name = identifier_symbol(args[0]).name
        target = args[0] if name in local else MString(name)
        return mk("set!", target, [args[1]])
    if head == "begin":
        return mk("begin", False, [], args)
    if head == "while":
        if not args:
            raise syntax_error("while: bad syntax in plan (expected (while test form ...))", span)
        return mk("while", False, [args[0]], args[1:])
    if head == "if":
        if len(args) not in (2, 3):
            raise syntax_error("if: bad syntax in plan (expected (if test then [else]))", span)
        return mk("if", False, [args[0]], [args[1]], args[2:])
    if head in ("when", "unless"):
        if not args:
            raise syntax_error(
                f"{head}: bad syntax in plan (expected ({head} test form ...))", span
            )
        then, alt = (args[1:], []) if head == "when" else ([], args[1:])
        return mk(
            "if",
            False,
            [args[0]],
            [make_list([c.alias("begin"), *then])] if then else [],
            [make_list([c.alias("begin"), *alt])] if alt else [],
        )
    if head in ("let", "let*"):
        if not args or (args[0] is not NIL and type(args[0]) is not Pair):
            raise syntax_error(
                f"{head}: bad syntax in plan (expected ({head} ((var init) ...) form ...))",
                span,
            )
        binds = [items(b, "(var init)", span) for b, _ in items(args[0], "(binding ...)", span)]
        if any(len(b) != 2 or not is_identifier(b[0][0]) for b in binds):
            raise syntax_error(f"{head}: each binding must be (var init)", span)
        names = [b[0][0] for b in binds]
        if head == "let*" and len(binds) > 1:
            inner = make_list(
                [
                    x.car,
                    make_list([make_list([binds[0][0][0], binds[0][1][0]])]),
                    make_list(
                        [
                            x.car,
                            make_list([make_list([n[0][0], n[1][0]]) for n in binds[1:]]),
                            *args[1:],
                        ]
                    ),
                ]
            )
            inner.span = span
            return _compile_step(ctx, c, inner, span, local)
        inner_local = local | {identifier_symbol(n).name for n in names}
        body = make_list(
            [
                c.alias("lambda"),
                make_list(names),
                make_list([L, *[_compile_step(ctx, c, f, span, inner_local) for f in args[1:]]]),
            ]
        )
        return _call(
            c,
            _let_step,
            _q(c, ctx),
            MString(head),
            _q(c, span),
            _q(c, [identifier_symbol(n).name for n in names]),
            make_list([L, *[b[1][0] for b in binds]]),
            body,
        )
    # a call of an action or plan
    return mk("call", MString(head), args)


@FORMS.special("define-plan", "(define-plan (name (arg initial) ...) plan-form ...)")
def _define_plan(ctx: _Plans, c, form, scope, tail, span):
    shape = "(define-plan (name (arg initial) ...) plan-form ...)"
    parts = items(form, shape, span)
    if len(parts) < 2:
        raise bad_syntax(form, shape, span)
    name, args, inits = _params(c, parts[1][0], shape, form, span)
    build = _plan_form(ctx, c, MString(name), args, inits, parts[2:], span)
    return c.compile(_declared_then_defined(c, name, build, span), scope, tail, span)


def _plan_form(ctx: _Plans, c, name_form, args, inits, parts, span):
    local = {identifier_symbol(a).name for a in args}
    body = make_list(
        [
            c.alias("lambda"),
            make_list(args),
            make_list(
                [c.alias("list"), *[_compile_step(ctx, c, f, s or span, local) for f, s in parts]]
            ),
        ]
    )
    return _call(
        c,
        _make_plan,
        _q(c, ctx),
        name_form,
        _q(c, span),
        _q(c, [identifier_symbol(a).name for a in args]),
        make_list([c.alias("list"), *inits]),
        body,
    )


@FORMS.special("plan", "(plan plan-form ...)")
def _plan(ctx: _Plans, c, form, scope, tail, span):
    parts = items(form, "(plan plan-form ...)", span)[1:]
    return c.compile(
        _plan_form(ctx, c, _call(c, _defining_name, _q(c, ctx.table)), [], [], parts, span),
        scope,
        tail,
        span,
    )


# --- running? and top-level start / stop ------------------------------------------


@FORMS.procedure("running?", 1, 1)
def _running(ctx: _Plans, x: object) -> Signal:
    if isinstance(x, ActionGroup):
        return x.action.trigger
    if isinstance(x, Plan):
        return x.trigger
    from grl.signals.signal import Cell

    if isinstance(x, Cell):
        return Running(x)
    raise LinkError(f"running?: {write_string(x)} is not an action or plan")


@FORMS.special("start", "(start (name arg ...))")
def _start(ctx: _Plans, c, form, scope, tail, span):
    parts = items(form, "(start (name arg ...))", span)
    if len(parts) != 2 or type(parts[1][0]) is not Pair or not is_identifier(parts[1][0].car):
        raise bad_syntax(form, "(start (name arg ...))", span)
    target = identifier_symbol(parts[1][0].car).name
    values = make_list([c.alias("list"), *parts[1][0].cdr])
    return c.compile(
        _call(c, _request, _q(c, ctx.table), _q(c, "start"), _q(c, target), values, _q(c, span)),
        scope,
        tail,
        span,
    )


@FORMS.special("stop", "(stop name)")
def _stop(ctx: _Plans, c, form, scope, tail, span):
    parts = items(form, "(stop name)", span)
    if len(parts) != 2 or not is_identifier(parts[1][0]):
        raise bad_syntax(form, "(stop name)", span)
    target = identifier_symbol(parts[1][0]).name
    return c.compile(
        _call(c, _request, _q(c, ctx.table), _q(c, "stop"), _q(c, target), _q(c, []), _q(c, span)),
        scope,
        tail,
        span,
    )


def _defining_name(table: SignalTable) -> MString:
    """The name of the definition being evaluated, for an anonymous action or plan."""
    return MString(table.defining_name())


def _request(table: SignalTable, what: str, target: str, values, span) -> object:
    """A top-level (start (name arg ...)) or (stop name)."""
    return table.request(what, target, list(values), span)
