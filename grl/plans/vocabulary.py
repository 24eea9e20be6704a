"""The plan vocabulary: one entry per plan form, the only place a form is defined.

An entry (`PlanForm`) holds everything about its form:

- `syntax(syntax)`: its syntax check and the Scheme code that builds its `Step` when the
  plan is defined (it is handed a `Syntax`, syntax.py: the form's parts and the helpers);
- `states(builder, step, next, context)`: the FSM states it compiles to, wired to `next`,
  returning its entry state (fsm.py hands it a `Builder`);
- `cost`: those states and the cycles the form takes in the plan (`table()` lists
  every entry's);
- `kinds`: the code of each state kind it introduces (`StateKind`; emit.py hands the
  code a `StateCode`). The kinds "do", "wait" and "branch" are shared by several forms.

forms.py (with syntax.py), fsm.py and emit.py keep what is common to every form (define-plan, the
sequencing of a body, a plan's code skeleton, the write ordering) and look a form up
here, so adding a form is `add(PlanForm(...))` (docs/plans.md, "Adding a plan form").
`RESERVED`, the names an action or plan may not take, is the table's names.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, NamedTuple

from grl.errors import LinkError
from grl.reader.datum import NIL, EmptyList, MString, Pair, make_list
from grl.scheme.compiler import items, syntax_error
from grl.scheme.procedures import apply_procedure
from grl.scheme.scope import identifier_symbol, is_identifier
from grl.signals.lifting import as_signal
from grl.signals.machine import SignalType
from grl.signals.signal import Signal, StateElement
from grl.source import Span
from grl.table import Table

from .model import WAKE_INIT, Step

if TYPE_CHECKING:  # the modules that hand an entry these objects import this one
    from .emit import StateCode
    from .fsm import Builder, State
    from .syntax import PlanContext, Syntax

SLACK_MS = 1e-6
"""A sleep's deadline counts as reached up to rounding (1 ns): `time` is cycle * dt,
and (k + 5) * 0.01 * 1000 may fall just short of k * 0.01 * 1000 + 50."""


class StateKind(NamedTuple):
    """A kind of FSM state: `code(emit, state)`, its lines given a `StateCode`; `waiting`:
    a running plan spends its cycles in it (tested first); `now`: its code reads `__now`
    (the cycle's time in ms); `check(state, register, value)`: the type check of its
    writes (types as `Typing.type_of` gives them), instead of the register's own;
    `asleep`: the state's first `own` register holds a time (ms; the state that leads to
    it writes it): while the plan's trigger stays set, the state does nothing until
    `__now` reaches it, so the plan's code is skipped until then (its wake time, fsm.py);
    its code writes `emit.awake()` when it moves on."""

    code: Callable[[StateCode, State], list[str]]
    waiting: bool = False
    now: bool = False
    check: Callable[[State, SignalType, SignalType], None] | None = None
    asleep: bool = False


class PlanForm(NamedTuple):
    """One plan form: its name, shape, syntax, states, cost and state kinds."""

    name: str
    shape: str
    syntax: Callable[[Syntax], Pair]
    states: Callable[[Builder, Step, int, str], int]
    cost: str
    kinds: dict[str, StateKind] = {}


KINDS: dict[str, StateKind] = {}
"""Every state kind by name: the shared ones and those of the forms."""


def _adding(form: PlanForm) -> None:
    if form.name == CALL.name:
        raise ValueError(f"plan form {form.name} is already defined")
    taken = [k for k in form.kinds if k in KINDS]
    if taken:
        raise ValueError(f"state kind {taken[0]} is already defined")
    KINDS.update(form.kinds)


def _removed(form: PlanForm) -> None:
    for k in form.kinds:
        del KINDS[k]


TABLE = Table[PlanForm]("plan form", on_add=_adding, on_remove=_removed)
"""The vocabulary (grl/table.py): `add(form)` refuses a name already there (or "call") and
a state kind already defined; `remove(name)` takes the form and its state kinds out;
`with added(form): ...` is the vocabulary with `form`, as it was after."""

FORMS: dict[str, PlanForm] = TABLE.entries
"""The plan forms by name, in the order they were added."""

RESERVED = FORMS.keys()
"""Plan form names (a live view of the table): not usable as action or plan names."""

add = TABLE.add
remove = TABLE.remove
added = TABLE.added


def form_of(kind: str) -> PlanForm | None:
    """The entry of a Step's kind: a form's name, or "call"."""
    return CALL if kind == CALL.name else FORMS.get(kind)


def table() -> str:
    """Every form's shape, states and cycles, one line each."""
    return "\n".join(f"{f.shape:24} {f.cost}" for f in (*FORMS.values(), CALL))


def register(
    ctx: PlanContext, span: Span | None, label: str, init: object = 0, anew: bool = False
) -> StateElement:
    """A register of the plan being defined (a let variable, a sleep's deadline): for a
    Step builder, run when the plan is defined, with the `ctx` the Syntax passed it.
    `anew`: keyed by the plan's version too, as its state is, so that it starts again
    from `init` when the plan is redefined (else it keeps its value, as a let variable)."""
    key: tuple = ctx.table.state_key()
    if anew:
        key = (*key, ctx.versions.get(ctx.table.defining_name(), 0))
    return StateElement("register", (), init, key, span, label)


def step(
    kind: str,
    span: Span | None,
    exprs: Iterable[object],
    body: Iterable[Step] = (),
    regs: Iterable[StateElement] = (),
) -> Step:
    """For a Step builder: a Step of `kind` whose `exprs` (values of expressions) are
    made signals, with sub-steps `body` and registers `regs`."""
    return Step(kind, span, None, [as_signal(x) for x in exprs], list(body), [], list(regs))


def steps_of(values: object) -> list[Step]:
    """The Steps that a Scheme list of the code of plan forms evaluated to."""
    assert isinstance(values, Pair | EmptyList), values
    out: list[Step] = []
    for x in values:
        assert isinstance(x, Step), x  # what the code of a plan form builds
        out.append(x)
    return out


def scheme_form(parts: list[object]) -> Pair:
    """The Scheme list of `parts` (at least one): a form of the code a syntax writes."""
    return Pair(parts[0], make_list(parts[1:]))


def indent(lines: list[str]) -> list[str]:
    return ["    " + x for x in lines]


# --- the state kinds several forms share ------------------------------------------


def _do(emit: StateCode, state: State) -> list[str]:
    """Run a thunk, write registers, go on."""
    lines: list[str] = []
    if state.thunk is not None:
        lines.append(f"__call({emit.name_of(state.thunk)}, ())")
    for reg, value in state.own:
        lines.append(emit.own(reg, emit.value(value)))
    for reg, value in state.writes:
        lines.append(emit.write(reg, emit.value(value)))
    return lines + emit.goto(state.next)


def _wait(emit: StateCode, state: State) -> list[str]:
    """Stay until the callee's trigger is clear, or the test holds."""
    if state.callee is not None:
        return [f"if {emit.code(state.callee)} is False:"] + indent(emit.goto(state.next))
    return emit.when(emit.code(state.test), emit.goto(state.next))


def _branch(emit: StateCode, state: State) -> list[str]:
    test = emit.code(state.test)
    if test in ("True", "False"):
        return emit.goto(state.next if test == "True" else state.alt)
    return (
        [f"if {test} is not False:"]
        + indent(emit.goto(state.next))
        + ["else:"]
        + indent(emit.goto(state.alt))
    )


KINDS.update(
    {"do": StateKind(_do), "wait": StateKind(_wait, waiting=True), "branch": StateKind(_branch)}
)


# --- the forms ---------------------------------------------------------------------


def _scheme_syntax(syntax: Syntax) -> Pair:
    return syntax.step_of(
        "scheme", False, [scheme_form([syntax.alias("lambda"), NIL, *syntax.args])]
    )


def _scheme_states(builder: Builder, step: Step, nxt: int, context: str) -> int:
    state = builder.new("do", "running Scheme code", step.span, context)
    state.thunk = step.exprs[0]
    state.next = nxt
    return state.sid


def _start_syntax(syntax: Syntax) -> Pair:
    syntax.need(1, "(start (name arg ...))")
    target = syntax.args[0]
    if type(target) is not Pair or not is_identifier(target.car):
        raise syntax_error(
            "start: bad syntax in plan (expected (start (name arg ...)))", syntax.span
        )
    args = [x for x, _ in items(target.cdr, "(start (name arg ...))", syntax.span)]
    return syntax.step_of("start", MString(identifier_symbol(target.car).name), args)


def _call_states(builder: Builder, step: Step, nxt: int, context: str) -> int:
    """A start, or a call: a start then a wait for the callee."""
    c = builder.target_of(step, len(step.exprs))
    wait = None
    if step.kind == "call":
        wait = builder.new("wait", f"waiting for {c.name}", step.span, context)
        wait.callee = c.trigger
        wait.in_call = True
        wait.next = nxt
    state = builder.new(
        "do", f"{'calling' if step.kind == 'call' else 'starting'} {c.name}", step.span, context
    )
    state.writes.append((c.trigger, True))
    state.writes.extend(zip(c.args, step.exprs))
    state.next = wait.sid if wait else nxt
    return state.sid


def _named_syntax(syntax: Syntax) -> Pair:
    """(stop name), (wait-action name)."""
    syntax.need(1, f"({syntax.head} name)")
    if not is_identifier(syntax.args[0]):
        raise syntax_error(f"{syntax.head}: expected the name of an action or plan", syntax.span)
    return syntax.step_of(syntax.head, MString(identifier_symbol(syntax.args[0]).name), [])


def _stop_states(builder: Builder, step: Step, nxt: int, context: str) -> int:
    c = builder.callee(step.target_name(), step.span)
    state = builder.new("do", f"stopping {c.name}", step.span, context)
    state.writes.append((c.trigger, False))
    state.next = nxt
    return state.sid


def _wait_action_states(builder: Builder, step: Step, nxt: int, context: str) -> int:
    c = builder.callee(step.target_name(), step.span)
    state = builder.new("wait", f"waiting for {c.name}", step.span, context)
    state.callee = c.trigger
    state.next = nxt
    return state.sid


def _wait_syntax(syntax: Syntax) -> Pair:
    syntax.need(1, "(wait expression)")
    return syntax.step_of("wait", False, [syntax.args[0]])


def _wait_states(builder: Builder, step: Step, nxt: int, context: str) -> int:
    state = builder.new("wait", "waiting", step.span, context)
    state.test = step.exprs[0]
    state.next = nxt
    return state.sid


def _sleep_step(ctx: PlanContext, span: Span | None, ms: object) -> Step:
    # reached until armed, and anew when the plan is redefined (it restarts at its
    # entry): the plan's wake time may be this deadline (fsm.py)
    deadline = register(ctx, span, "sleep deadline", WAKE_INIT, anew=True)
    return step("sleep", span, [ms], regs=[deadline])


def _sleep_syntax(syntax: Syntax) -> Pair:
    syntax.need(1, "(sleep expression)")
    return syntax.build(_sleep_step, syntax.args[0])


def _sleep_states(builder: Builder, step: Step, nxt: int, context: str) -> int:
    deadline = step.regs[0]
    wait = builder.new("sleep-wait", "sleeping", step.span, context)
    wait.own.append((deadline, None))
    wait.next = nxt
    arm = builder.new("sleep-arm", "starting to sleep", step.span, context)
    arm.own.append((deadline, step.exprs[0]))
    arm.next = wait.sid
    return arm.sid


def _sleep_arm(emit: StateCode, state: State) -> list[str]:
    ((reg, ms),) = state.own
    # the deadline is kept less the slack, so the wait is one comparison
    return [emit.own(reg, f"__now + {emit.code(ms)} - {SLACK_MS!r}")] + emit.goto(state.next)


def _sleep_wait(emit: StateCode, state: State) -> list[str]:
    ((reg, _),) = state.own
    return [f"if __now >= {emit.code(reg)}:"] + indent(emit.awake() + emit.goto(state.next))


def _sleep_check(state: State, register: SignalType, value: SignalType) -> None:
    if value.shape or value.vtype not in ("number", "any"):
        raise LinkError(
            f"sleep: the duration {value.label} is {value.text}, not a number of ms", state.span
        )


def _set_syntax(syntax: Syntax) -> Pair:
    syntax.need(2, "(set! register expression)")
    if not is_identifier(syntax.args[0]):
        raise syntax_error("set!: the target must be a register name", syntax.span)
    name = identifier_symbol(syntax.args[0]).name
    target = syntax.args[0] if name in syntax.local else MString(name)
    return syntax.step_of("set!", target, [syntax.args[1]])


def _set_states(builder: Builder, step: Step, nxt: int, context: str) -> int:
    target = step.target
    if isinstance(target, str):  # a global register, by name
        reg = builder.register(target, step.span)
    else:  # one of the plan's own
        assert isinstance(target, Signal), target
        reg = target
    label = reg.name or str(target)
    label = label.removeprefix(f"{builder.plan.name} arg ")  # an argument: its own name
    state = builder.new("do", f"setting {label}", step.span, context)
    (state.own if id(reg) in builder.own else state.writes).append((reg, step.exprs[0]))
    state.next = nxt
    return state.sid


def _begin_syntax(syntax: Syntax) -> Pair:
    return syntax.step_of("begin", False, [], syntax.args)


def _begin_states(builder: Builder, step: Step, nxt: int, context: str) -> int:
    return builder.seq(step.body, nxt, context)


def _while_syntax(syntax: Syntax) -> Pair:
    if not syntax.args:
        raise syntax_error(
            "while: bad syntax in plan (expected (while test form ...))", syntax.span
        )
    return syntax.step_of("while", False, [syntax.args[0]], syntax.args[1:])


def _while_states(builder: Builder, step: Step, nxt: int, context: str) -> int:
    t = builder.new("branch", "testing the loop", step.span, "while loop")
    t.test = step.exprs[0]
    t.next = builder.seq(step.body, t.sid, "while loop")
    t.alt = nxt
    return t.sid


def _if_syntax(syntax: Syntax) -> Pair:
    if len(syntax.args) not in (2, 3):
        raise syntax_error("if: bad syntax in plan (expected (if test then [else]))", syntax.span)
    return syntax.step_of("if", False, [syntax.args[0]], [syntax.args[1]], syntax.args[2:])


def _if_states(builder: Builder, step: Step, nxt: int, context: str) -> int:
    t = builder.new("branch", "testing", step.span, context or "if")
    t.test = step.exprs[0]
    t.next = builder.seq(step.body, nxt, context or "if")
    t.alt = builder.seq(step.alt, nxt, context or "if")
    return t.sid


def _when_syntax(syntax: Syntax) -> Pair:
    """(when test form ...) and (unless test form ...): an if step."""
    if not syntax.args:
        raise syntax_error(
            f"{syntax.head}: bad syntax in plan (expected ({syntax.head} test form ...))",
            syntax.span,
        )
    then, alt = (syntax.args[1:], []) if syntax.head == "when" else ([], syntax.args[1:])
    return syntax.step_of(
        "if",
        False,
        [syntax.args[0]],
        [scheme_form([syntax.alias("begin"), *then])] if then else [],
        [scheme_form([syntax.alias("begin"), *alt])] if alt else [],
    )


def _let_step(
    ctx: PlanContext,
    span: Span | None,
    kind: MString | str,
    names: list[str],
    inits: Iterable[object],
    body: object,
) -> Step:
    kind = kind.s if isinstance(kind, MString) else kind
    regs = [register(ctx, span, n) for n in names]
    return step(kind, span, list(inits), steps_of(apply_procedure(body, tuple(regs))), regs)


def _let_syntax(syntax: Syntax) -> Pair:
    head, args, span = syntax.head, syntax.args, syntax.span
    if not args or (args[0] is not NIL and type(args[0]) is not Pair):
        raise syntax_error(
            f"{head}: bad syntax in plan (expected ({head} ((var init) ...) form ...))", span
        )
    binds = [items(b, "(var init)", span) for b, _ in items(args[0], "(binding ...)", span)]
    if any(len(b) != 2 or not is_identifier(b[0][0]) for b in binds):
        raise syntax_error(f"{head}: each binding must be (var init)", span)
    names = [n for b in binds if is_identifier(n := b[0][0])]  # all of them (checked)
    if head == "let*" and len(binds) > 1:  # (let* (b) (let* (more) form ...))
        rest = make_list([make_list([n[0][0], n[1][0]]) for n in binds[1:]])
        first = scheme_form([scheme_form([binds[0][0][0], binds[0][1][0]])])
        inner = scheme_form(
            [syntax.form.car, first, scheme_form([syntax.form.car, rest, *args[1:]])]
        )
        inner.span = span
        return syntax.compile(inner, syntax.local)
    inner_local = syntax.local | {identifier_symbol(n).name for n in names}
    body = make_list(
        [
            syntax.alias("lambda"),
            make_list(names),
            scheme_form(
                [syntax.alias("list"), *[syntax.compile(f, inner_local) for f in args[1:]]]
            ),
        ]
    )
    return syntax.build(
        _let_step,
        syntax.quote(MString(head)),
        syntax.quote([identifier_symbol(n).name for n in names]),
        scheme_form([syntax.alias("list"), *[b[1][0] for b in binds]]),
        body,
    )


def _let_states(builder: Builder, step: Step, nxt: int, context: str) -> int:
    state = builder.new(
        "do", "binding " + ", ".join(r.label() for r in step.regs), step.span, context
    )
    state.own.extend(zip(step.regs, step.exprs))
    builder.fsm.lets.extend(zip(step.regs, step.exprs))
    builder.own.update(id(r) for r in step.regs)
    state.next = builder.seq(step.body, nxt, context)
    return state.sid


def _call_syntax(syntax: Syntax) -> Pair:
    return syntax.step_of("call", MString(syntax.head), syntax.args)


CALL = PlanForm(
    "call",
    "(a e ...)",
    _call_syntax,
    _call_states,
    "S: start a -> W; W: wait-action a -> next   >= 3",
)
"""A call of an action or plan: any other head (not in FORMS, so not reserved)."""

for _form in (
    PlanForm("scheme", "(scheme e)", _scheme_syntax, _scheme_states, "S: run e -> next   1"),
    PlanForm(
        "start",
        "(start (a e...))",
        _start_syntax,
        _call_states,
        "S: a.trigger := #t, a.args := e -> next   1",
    ),
    PlanForm("stop", "(stop a)", _named_syntax, _stop_states, "S: a.trigger := #f -> next   1"),
    PlanForm(
        "wait-action",
        "(wait-action a)",
        _named_syntax,
        _wait_action_states,
        "S: if a.trigger clear -> next, else stay   >= 1",
    ),
    PlanForm("wait", "(wait e)", _wait_syntax, _wait_states, "S: if e -> next, else stay   >= 1"),
    PlanForm(
        "sleep",
        "(sleep ms)",
        _sleep_syntax,
        _sleep_states,
        "S1: d := now_ms + ms -> S2; S2: if now_ms >= d -> next   >= 2",
        {
            "sleep-arm": StateKind(_sleep_arm, now=True, check=_sleep_check),
            "sleep-wait": StateKind(_sleep_wait, waiting=True, now=True, asleep=True),
        },
    ),
    PlanForm("set!", "(set! r e)", _set_syntax, _set_states, "S: r := e -> next   1"),
    PlanForm(
        "begin",
        "(begin f ...)",
        _begin_syntax,
        _begin_states,
        "the states of f ... in order (none for (begin))   0 + body",
    ),
    PlanForm(
        "while",
        "(while e b ...)",
        _while_syntax,
        _while_states,
        "T: if e -> C[b ..., T] else -> next   1 per test + body",
    ),
    PlanForm(
        "if", "(if e c a)", _if_syntax, _if_states, "T: if e -> C[c] else -> C[a]   1 + branch"
    ),
    PlanForm("when", "(when e f ...)", _when_syntax, _if_states, "(if e (begin f ...))"),
    PlanForm(
        "unless", "(unless e f ...)", _when_syntax, _if_states, "(if e (begin) (begin f ...))"
    ),
    PlanForm(
        "let",
        "(let ((v e) ...) b ...)",
        _let_syntax,
        _let_states,
        "S: v := e ... (all read the same cycle) -> C[b]   1 + body",
    ),
    PlanForm(
        "let*",
        "(let* ((v e) ...) b ...)",
        _let_syntax,
        _let_states,
        "one binding state per variable, then the body",
    ),
):
    add(_form)
