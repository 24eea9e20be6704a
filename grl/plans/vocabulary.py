"""The plan vocabulary: one entry per plan form, the only place a form is defined.

An entry (`PlanForm`) holds everything about its form:

- `syntax(s)`: its syntax check and the Scheme code that builds its `Step` when the
  plan is defined (forms.py hands it a `Syntax`: the form's parts and the helpers);
- `states(b, step, next, context)`: the FSM states it compiles to, wired to `next`,
  returning its entry state (fsm.py hands it a `Builder`);
- `cost`: those states and the cycles the form takes in the plan (`table()` lists
  every entry's);
- `kinds`: the code of each state kind it introduces (`StateKind`; emit.py hands the
  code a `StateCode`). The kinds "do", "wait" and "branch" are shared by several forms.

forms.py, fsm.py and emit.py keep what is common to every form (define-plan, the
sequencing of a body, a plan's code skeleton, the write ordering) and look a form up
here, so adding a form is `add(PlanForm(...))` (docs/plans.md, "Adding a plan form").
`RESERVED`, the names an action or plan may not take, is the table's names.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import NamedTuple

from grl.errors import LinkError
from grl.reader.datum import NIL, MString, Pair, make_list
from grl.scheme.compiler import items, syntax_error
from grl.scheme.procedures import apply_procedure
from grl.scheme.scope import identifier_symbol, is_identifier
from grl.signals.lifting import as_signal
from grl.signals.signal import StateElement

from .model import Step

SLACK_MS = 1e-6
"""A sleep's deadline counts as reached up to rounding (1 ns): `time` is cycle * dt,
and (k + 5) * 0.01 * 1000 may fall just short of k * 0.01 * 1000 + 50."""


class StateKind(NamedTuple):
    """A kind of FSM state: `code(k, state)`, its lines given a `StateCode`; `waiting`:
    a running plan spends its cycles in it (tested first); `now`: its code reads `__now`
    (the cycle's time in ms); `check(state, register, value)`: the type check of its
    writes (types as `Typing.type_of` gives them), instead of the register's own."""

    code: Callable
    waiting: bool = False
    now: bool = False
    check: Callable | None = None


class PlanForm(NamedTuple):
    """One plan form: its name, shape, syntax, states, cost and state kinds."""

    name: str
    shape: str
    syntax: Callable
    states: Callable
    cost: str
    kinds: dict[str, StateKind] = {}


FORMS: dict[str, PlanForm] = {}
"""The plan forms by name, in the order they were added."""

KINDS: dict[str, StateKind] = {}
"""Every state kind by name: the shared ones and those of the forms."""

RESERVED = FORMS.keys()
"""Plan form names (a live view of the table): not usable as action or plan names."""


def add(form: PlanForm) -> PlanForm:
    """Add `form` to the vocabulary (a name already there, or a state kind, is refused)."""
    if form.name in FORMS or form.name == CALL.name:
        raise ValueError(f"plan form {form.name} is already defined")
    taken = [k for k in form.kinds if k in KINDS]
    if taken:
        raise ValueError(f"state kind {taken[0]} is already defined")
    FORMS[form.name] = form
    KINDS.update(form.kinds)
    return form


def remove(name: str) -> None:
    """Take the form `name` and its state kinds out of the vocabulary."""
    form = FORMS.pop(name)
    for k in form.kinds:
        del KINDS[k]


@contextmanager
def added(form: PlanForm) -> Iterator[PlanForm]:
    """`with added(form): ...`: the vocabulary with `form`, as it was after."""
    add(form)
    try:
        yield form
    finally:
        remove(form.name)


def form_of(kind: str) -> PlanForm | None:
    """The entry of a Step's kind: a form's name, or "call"."""
    return CALL if kind == CALL.name else FORMS.get(kind)


def table() -> str:
    """Every form's shape, states and cycles, one line each."""
    return "\n".join(f"{f.shape:24} {f.cost}" for f in (*FORMS.values(), CALL))


def register(ctx: object, span, label: str, init: object = 0) -> StateElement:
    """A register of the plan being defined (a let variable, a sleep's deadline): for a
    Step builder, run when the plan is defined, with the `ctx` the Syntax passed it."""
    return StateElement("register", (), init, ctx.table.state_key(), span, label)


def step(kind: str, span, exprs: list, body: list = (), regs: list = ()) -> Step:
    """For a Step builder: a Step of `kind` whose `exprs` (values of expressions) are
    made signals, with sub-steps `body` and registers `regs`."""
    return Step(kind, span, None, [as_signal(x) for x in exprs], list(body), [], list(regs))


def indent(lines: list[str]) -> list[str]:
    return ["    " + x for x in lines]


# --- the state kinds several forms share ------------------------------------------


def _do(k, st) -> list[str]:
    """Run a thunk, write registers, go on."""
    lines: list[str] = []
    if st.thunk is not None:
        lines.append(f"__call({k.name_of(st.thunk)}, ())")
    for reg, value in st.own:
        lines.append(k.own(reg, k.value(value)))
    for reg, value in st.writes:
        lines.append(k.write(reg, k.value(value)))
    return lines + k.goto(st.next)


def _wait(k, st) -> list[str]:
    """Stay until the callee's trigger is clear, or the test holds."""
    if st.callee is not None:
        return [f"if {k.code(st.callee)} is False:"] + indent(k.goto(st.next))
    return k.when(k.code(st.test), k.goto(st.next))


def _branch(k, st) -> list[str]:
    test = k.code(st.test)
    if test in ("True", "False"):
        return k.goto(st.next if test == "True" else st.alt)
    return (
        [f"if {test} is not False:"] + indent(k.goto(st.next)) + ["else:"] + indent(k.goto(st.alt))
    )


KINDS.update(
    {"do": StateKind(_do), "wait": StateKind(_wait, waiting=True), "branch": StateKind(_branch)}
)


# --- the forms ---------------------------------------------------------------------


def _scheme_syntax(s) -> Pair:
    return s.step_of("scheme", False, [make_list([s.alias("lambda"), NIL, *s.args])])


def _scheme_states(b, step: Step, nxt: int, context: str) -> int:
    s = b.new("do", "running Scheme code", step.span, context)
    s.thunk = step.exprs[0]
    s.next = nxt
    return s.sid


def _start_syntax(s) -> Pair:
    s.need(1, "(start (name arg ...))")
    target = s.args[0]
    if type(target) is not Pair or not is_identifier(target.car):
        raise syntax_error("start: bad syntax in plan (expected (start (name arg ...)))", s.span)
    return s.step_of("start", MString(identifier_symbol(target.car).name), list(target.cdr))


def _call_states(b, step: Step, nxt: int, context: str) -> int:
    """A start, or a call: a start then a wait for the callee."""
    c = b.target_of(step, len(step.exprs))
    wait = None
    if step.kind == "call":
        wait = b.new("wait", f"waiting for {c.name}", step.span, context)
        wait.callee = c.trigger
        wait.in_call = True
        wait.next = nxt
    s = b.new(
        "do", f"{'calling' if step.kind == 'call' else 'starting'} {c.name}", step.span, context
    )
    s.writes.append((c.trigger, True))
    s.writes.extend(zip(c.args, step.exprs))
    s.next = wait.sid if wait else nxt
    return s.sid


def _named_syntax(s) -> Pair:
    """(stop name), (wait-action name)."""
    s.need(1, f"({s.head} name)")
    if not is_identifier(s.args[0]):
        raise syntax_error(f"{s.head}: expected the name of an action or plan", s.span)
    return s.step_of(s.head, MString(identifier_symbol(s.args[0]).name), [])


def _stop_states(b, step: Step, nxt: int, context: str) -> int:
    c = b.callee(step.target, step.span)
    s = b.new("do", f"stopping {c.name}", step.span, context)
    s.writes.append((c.trigger, False))
    s.next = nxt
    return s.sid


def _wait_action_states(b, step: Step, nxt: int, context: str) -> int:
    c = b.callee(step.target, step.span)
    s = b.new("wait", f"waiting for {c.name}", step.span, context)
    s.callee = c.trigger
    s.next = nxt
    return s.sid


def _wait_syntax(s) -> Pair:
    s.need(1, "(wait expression)")
    return s.step_of("wait", False, [s.args[0]])


def _wait_states(b, step: Step, nxt: int, context: str) -> int:
    s = b.new("wait", "waiting", step.span, context)
    s.test = step.exprs[0]
    s.next = nxt
    return s.sid


def _sleep_step(ctx: object, span, ms: object) -> Step:
    return step("sleep", span, [ms], regs=[register(ctx, span, "sleep deadline", 0.0)])


def _sleep_syntax(s) -> Pair:
    s.need(1, "(sleep expression)")
    return s.build(_sleep_step, s.args[0])


def _sleep_states(b, step: Step, nxt: int, context: str) -> int:
    deadline = step.regs[0]
    wait = b.new("sleep-wait", "sleeping", step.span, context)
    wait.own.append((deadline, None))
    wait.next = nxt
    arm = b.new("sleep-arm", "starting to sleep", step.span, context)
    arm.own.append((deadline, step.exprs[0]))
    arm.next = wait.sid
    return arm.sid


def _sleep_arm(k, st) -> list[str]:
    ((reg, ms),) = st.own
    # the deadline is kept less the slack, so the wait is one comparison
    return [k.own(reg, f"__now + {k.code(ms)} - {SLACK_MS!r}")] + k.goto(st.next)


def _sleep_wait(k, st) -> list[str]:
    ((reg, _),) = st.own
    return [f"if __now >= {k.code(reg)}:"] + indent(k.goto(st.next))


def _sleep_check(st, r, v) -> None:
    if v.shape or v.vtype not in ("number", "any"):
        raise LinkError(f"sleep: the duration {v.label} is {v.text}, not a number of ms", st.span)


def _set_syntax(s) -> Pair:
    s.need(2, "(set! register expression)")
    if not is_identifier(s.args[0]):
        raise syntax_error("set!: the target must be a register name", s.span)
    name = identifier_symbol(s.args[0]).name
    target = s.args[0] if name in s.local else MString(name)
    return s.step_of("set!", target, [s.args[1]])


def _set_states(b, step: Step, nxt: int, context: str) -> int:
    target = step.target
    reg = target if not isinstance(target, str) else b.register(target, step.span)
    label = getattr(reg, "name", None) or str(target)
    label = label.removeprefix(f"{b.plan.name} arg ")  # an argument: its own name
    s = b.new("do", f"setting {label}", step.span, context)
    (s.own if id(reg) in b.own else s.writes).append((reg, step.exprs[0]))
    s.next = nxt
    return s.sid


def _begin_syntax(s) -> Pair:
    return s.step_of("begin", False, [], s.args)


def _begin_states(b, step: Step, nxt: int, context: str) -> int:
    return b.seq(step.body, nxt, context)


def _while_syntax(s) -> Pair:
    if not s.args:
        raise syntax_error("while: bad syntax in plan (expected (while test form ...))", s.span)
    return s.step_of("while", False, [s.args[0]], s.args[1:])


def _while_states(b, step: Step, nxt: int, context: str) -> int:
    t = b.new("branch", "testing the loop", step.span, "while loop")
    t.test = step.exprs[0]
    t.next = b.seq(step.body, t.sid, "while loop")
    t.alt = nxt
    return t.sid


def _if_syntax(s) -> Pair:
    if len(s.args) not in (2, 3):
        raise syntax_error("if: bad syntax in plan (expected (if test then [else]))", s.span)
    return s.step_of("if", False, [s.args[0]], [s.args[1]], s.args[2:])


def _if_states(b, step: Step, nxt: int, context: str) -> int:
    t = b.new("branch", "testing", step.span, context or "if")
    t.test = step.exprs[0]
    t.next = b.seq(step.body, nxt, context or "if")
    t.alt = b.seq(step.alt, nxt, context or "if")
    return t.sid


def _when_syntax(s) -> Pair:
    """(when test form ...) and (unless test form ...): an if step."""
    if not s.args:
        raise syntax_error(
            f"{s.head}: bad syntax in plan (expected ({s.head} test form ...))", s.span
        )
    then, alt = (s.args[1:], []) if s.head == "when" else ([], s.args[1:])
    return s.step_of(
        "if",
        False,
        [s.args[0]],
        [make_list([s.alias("begin"), *then])] if then else [],
        [make_list([s.alias("begin"), *alt])] if alt else [],
    )


def _let_step(ctx: object, span, kind: object, names: list, inits: object, body) -> Step:
    kind = kind.s if isinstance(kind, MString) else kind
    regs = [register(ctx, span, n) for n in names]
    return step(kind, span, list(inits), apply_procedure(body, tuple(regs)), regs)


def _let_syntax(s) -> Pair:
    head, args, span = s.head, s.args, s.span
    if not args or (args[0] is not NIL and type(args[0]) is not Pair):
        raise syntax_error(
            f"{head}: bad syntax in plan (expected ({head} ((var init) ...) form ...))", span
        )
    binds = [items(b, "(var init)", span) for b, _ in items(args[0], "(binding ...)", span)]
    if any(len(b) != 2 or not is_identifier(b[0][0]) for b in binds):
        raise syntax_error(f"{head}: each binding must be (var init)", span)
    names = [b[0][0] for b in binds]
    if head == "let*" and len(binds) > 1:  # (let* (b) (let* (more) form ...))
        rest = make_list([make_list([n[0][0], n[1][0]]) for n in binds[1:]])
        first = make_list([make_list([binds[0][0][0], binds[0][1][0]])])
        inner = make_list([s.form.car, first, make_list([s.form.car, rest, *args[1:]])])
        inner.span = span
        return s.compile(inner, s.local)
    inner_local = s.local | {identifier_symbol(n).name for n in names}
    body = make_list(
        [
            s.alias("lambda"),
            make_list(names),
            make_list([s.alias("list"), *[s.compile(f, inner_local) for f in args[1:]]]),
        ]
    )
    return s.build(
        _let_step,
        s.quote(MString(head)),
        s.quote([identifier_symbol(n).name for n in names]),
        make_list([s.alias("list"), *[b[1][0] for b in binds]]),
        body,
    )


def _let_states(b, step: Step, nxt: int, context: str) -> int:
    s = b.new("do", "binding " + ", ".join(r.name for r in step.regs), step.span, context)
    s.own.extend(zip(step.regs, step.exprs))
    b.fsm.lets.extend(zip(step.regs, step.exprs))
    b.own.update(id(r) for r in step.regs)
    s.next = b.seq(step.body, nxt, context)
    return s.sid


def _call_syntax(s) -> Pair:
    return s.step_of("call", MString(s.head), s.args)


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
            "sleep-wait": StateKind(_sleep_wait, waiting=True, now=True),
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
