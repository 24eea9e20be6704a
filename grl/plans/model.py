"""What `define-action` and `define-plan` build: actions, plans and plan forms.

An `Action` is a behavior whose activation is its trigger register; a `Plan` is a
tree of `Step`s whose signal expressions were evaluated when the plan was defined.
Both name their callees as strings, looked up in the signal table when the network
is linked (so plans may be written in any order, and follow redefinitions).
"""

from __future__ import annotations

from grl.signals.signal import Group, GroupType, Signal, StateElement
from grl.source import Span


class Step:
    """One plan form. `kind` is scheme, call, start, stop, wait-action, sleep, wait,
    set!, begin, while, if, let, let*; `exprs` are signals (or a thunk for scheme)."""

    __slots__ = ("kind", "target", "exprs", "body", "alt", "regs", "span")

    def __init__(self, kind: str, span: Span | None, target: str | None = None,
                 exprs: list | None = None, body: list | None = None,
                 alt: list | None = None, regs: list | None = None) -> None:
        self.kind = kind
        self.target = target  # the action/plan called, started, stopped; set!'s register
        self.exprs = exprs or []
        self.body = body or []  # sub-steps (while/if/let bodies; begin's forms)
        self.alt = alt or []  # if's alternative
        self.regs = regs or []  # let variables: their registers
        self.span = span


class Action:
    """An action: trigger and argument registers, clauses, motor vector.

    The cell of a defined action holds an `ActionGroup`: the behavior (trigger,
    motor vector), which is what arbitration sees, carrying the Action."""

    def __init__(self, name: str, trigger: StateElement, args: dict[str, StateElement],
                 trigger_when: object, terminate_when: object, motor: object,
                 span: Span | None) -> None:
        self.name = name
        self.trigger = trigger
        self.args = args
        self.trigger_when = trigger_when
        self.terminate_when = terminate_when
        self.motor = motor
        self.span = span


class Plan(Signal):
    """A plan: a void signal that turns actions and plans on and off."""

    __slots__ = ("trigger", "args", "steps", "version", "state")
    kind = "plan"

    def __init__(self, name: str, trigger: StateElement, args: dict[str, StateElement],
                 steps: list[Step], version: int, span: Span | None) -> None:
        super().__init__((), name, span)
        self.trigger = trigger
        self.args = args
        self.steps = steps
        self.version = version
        # the FSM's state register: keyed by version, so a redefinition restarts it
        self.state = StateElement("register", (), -1, (name, "state", version), span,
                                  f"{name} state")


class ActionGroup(Group):
    """The behavior of an action (activation: its trigger), with the action itself."""

    __slots__ = ("action",)

    def __init__(self, gtype: GroupType, action: Action) -> None:
        super().__init__(gtype, (action.trigger, action.motor), action.span)
        self.action = action
