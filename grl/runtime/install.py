"""What installing a new step function carries over from the running one: the state
by key, the host's input values, and the description of the definitions."""

from __future__ import annotations

from typing import Any

from grl.compiler.change import Change
from grl.compiler.network import GroupNode, Node
from grl.compiler.step import StepFunction
from grl.errors import InputError
from grl.signals.machine import machines
from grl.signals.table import SignalTable

from .records import Definition
from .values import check_input, kept

State = dict[tuple[Any, ...], tuple[Any, Any]]
"""A relink's committed values by slot key: (value, the slot's initial value)."""


def carried_state(
    old: StepFunction | None,
    step: StepFunction,
    change: Change | None,
    state_vec: list[Any],
    state: State,
) -> tuple[list[Any], State]:
    """The committed state for `step`, from the running one's (`state_vec`) and the
    values an earlier relink set aside (`state`).

    State survives by key: a slot whose (definition, ordinal, kind) is in the running
    program keeps its committed value if its type and shape are still the element's
    (values.kept); a new one (or one that left the program and came back) starts from
    its initial value."""
    if old is not None and step.renewed is not None and change is not None:
        # the same slots but these, whose keys are new to the program (a redefined
        # plan's state, elements.py): they start from their initial values
        state_vec = list(state_vec)
        for j in step.renewed:
            state_vec[j] = step.slots[j].init
        return state_vec, state
    if old is not None and step.slots is old.slots:  # the same slots: the same state
        return state_vec, state
    if old is not None:
        state = {s.key: (v, s.init) for s, v in zip(old.slots, state_vec)}
    out: list[Any] = []
    seen = set()
    for s in step.slots:  # a key twice in one program: the later one is new
        out.append(s.init if s.key in seen else kept(state, s))
        seen.add(s.key)
    return out, {}


def carried_inputs(step: StepFunction, inputs: dict[str, object]) -> dict[str, object]:
    """The host-supplied input values that still fit their input's default."""
    out = {}
    for n in step.network.inputs:
        if n.label in inputs:
            try:
                out[n.label] = check_input(n.label, inputs[n.label], n.value)
            except InputError:
                pass
    return out


def describe_definitions(table: SignalTable, step: StepFunction) -> list[Definition]:
    """What the program of `step` defines, made when it is installed, while the table
    agrees with it (a host thread may ask during the next evaluation, which changes
    the table)."""
    net = step.network
    elements = machines(table)
    out = []
    for name, cell in list(table.cells.items()):
        x = net.cells.get(name)
        if x is None:
            continue
        role = elements[name].role if name in elements else cell.role
        vtype, shape = _type_of(x)
        default = x.value if role == "input" and isinstance(x, Node) else None
        out.append(Definition(name, role, vtype, shape, net.spans.get(name), default))
    return out


def redescribed(
    table: SignalTable, step: StepFunction, definitions: list[Definition], at: dict[str, int]
) -> list[Definition]:
    """After an incremental relink (the same definitions, some of them moved, new
    signals added): the definitions, `at` (name → index) updated in place."""
    net, out = step.network, list(definitions)
    for name in table.changed():
        i = at.get(name)
        if i is None:  # a new signal (never an element: a new one relinks in full)
            at[name] = len(out)
            vtype, shape = _type_of(net.cells[name])
            out.append(Definition(name, table.cells[name].role, vtype, shape, net.spans.get(name)))
        else:
            out[i] = out[i]._replace(span=net.spans.get(name))
    return out


def _type_of(x: Node | GroupNode) -> tuple[str, tuple[int, ...]]:
    """A linked definition's type and shape, as Definition says them (a group: its type)."""
    return (x.gtype.name, ()) if isinstance(x, GroupNode) else (x.vtype, x.shape)
