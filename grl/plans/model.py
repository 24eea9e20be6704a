"""What `define-action` and `define-plan` build: actions, plans and plan forms.

An `Action` is a behavior whose activation is its trigger register; a `Plan` is a
tree of `Step`s whose signal expressions were evaluated when the plan was defined.
Both name their callees as strings, looked up in the signal table when the network
is linked (so plans may be written in any order, and follow redefinitions).
"""

from __future__ import annotations

from grl.signals.machine import Linked, Linking, MachineGroup, StateMachine
from grl.signals.signal import GroupType, Signal, StateElement
from grl.source import Span


def _link(elements: dict, linking: Linking) -> Linked:
    """Actions and plans are one family: a plan calls both (linking.py)."""
    from .linking import link_plans

    return link_plans(elements, linking)


WAKE_INIT = 0.0
"""A plan's wake time when it is not sleeping: any time has reached it (`time` is never
negative, and may start again from 0: `rt.run(hz=...)` counts from its start)."""


class Step:
    """One plan form. `kind` names its entry in vocabulary.py (scheme, call, start,
    stop, wait-action, sleep, wait, set!, begin, while, if, let, let*, or a form added
    there); `exprs` are signals (or a thunk for scheme)."""

    __slots__ = ("kind", "target", "exprs", "body", "alt", "regs", "span")

    def __init__(
        self,
        kind: str,
        span: Span | None,
        target: object = None,
        exprs: list[object] | None = None,
        body: list[Step] | None = None,
        alt: list[Step] | None = None,
        regs: list[StateElement] | None = None,
    ) -> None:
        self.kind = kind
        # the action/plan called, started, stopped (its name); set!'s register (its
        # signal, or its name for a global register); False for the other forms
        self.target = target
        self.exprs = exprs or []
        self.body = body or []  # sub-steps (while/if/let bodies; begin's forms)
        self.alt = alt or []  # if's alternative
        self.regs = regs or []  # let variables: their registers
        self.span = span

    def target_name(self) -> str:
        """The name of the action or plan the step calls, starts, stops or waits for."""
        assert isinstance(self.target, str), self.target
        return self.target


class Action(StateMachine):
    """An action: trigger and argument registers, clauses, motor vector.

    The cell of a defined action holds an `ActionGroup`: the behavior (trigger,
    motor vector), which is what arbitration sees, carrying the Action. As an
    element (grl/signals/machine.py) it is linked with the plans (linking.py)."""

    role = "action"
    family = staticmethod(_link)
    name: str

    def __init__(
        self,
        name: str,
        trigger: StateElement,
        args: dict[str, StateElement],
        trigger_when: object,
        terminate_when: object,
        motor: object,
        span: Span | None,
    ) -> None:
        self.name = name
        self.trigger = trigger
        self.args = args
        self.trigger_when = trigger_when
        self.terminate_when = terminate_when
        self.motor = motor
        self.span = span


class Plan(Signal, StateMachine):
    """A plan: a void signal that turns actions and plans on and off (as a signal, its
    value is its trigger); an element linked with the actions (linking.py)."""

    __slots__ = ("trigger", "args", "steps", "version", "state", "wake")
    name: str  # a plan always has its name
    kind = "plan"
    role = "plan"
    family = staticmethod(_link)

    def __init__(
        self,
        name: str,
        trigger: StateElement,
        args: dict[str, StateElement],
        steps: list[Step],
        version: int,
        span: Span | None,
    ) -> None:
        super().__init__((), name, span)
        self.trigger = trigger
        self.args = args
        self.steps = steps
        self.version = version
        # the FSM's state register: keyed by version, so a redefinition restarts it
        self.state = StateElement(
            "register", (), -1, (name, "state", version), span, f"{name} state"
        )
        # its wake time (ms): until `time` reaches it, a running plan that is sleeping
        # has nothing to do and its code is skipped (emit.py); keyed as its state is
        self.wake = StateElement(
            "register", (), WAKE_INIT, (name, "wake", version), span, f"{name} wake time"
        )


class ActionGroup(MachineGroup):
    """The behavior of an action (activation: its trigger), with the action itself."""

    __slots__ = ()

    def __init__(self, gtype: GroupType, action: Action) -> None:
        super().__init__(gtype, (action.trigger, action.motor), action, action.span)

    @property
    def action(self) -> Action:
        assert isinstance(self.machine, Action)  # what __init__ was given
        return self.machine
