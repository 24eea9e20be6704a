"""What an input changed, as a session tells it: `redefined NAME` for each definition
that was there before it (a new name is not news), `NAME restarted` for each running plan
that a redefinition sent back to its entry."""

from __future__ import annotations

from grl import GrlError, Runtime
from grl.reader import read_all

ENTRY = "starting at its entry"  # how plan_state describes a plan at its entry


class Before:
    """The program before an input: its definitions (a signal by name, a Scheme global by
    identity) and each running plan's state. Take it without the runtime's lock held:
    the plans are read under it."""

    def __init__(self, rt: Runtime, plans: list[str]) -> None:
        self.definitions = definitions(rt)
        with rt.lock:
            self.plans = plan_states(rt, plans)

    def changes(self, rt: Runtime, plans: list[str]) -> list[str]:
        """What the input since changed, in the words the session says it."""
        out = [f"redefined {n}" for n in rt.changed if f"signal {n}" in self.definitions]
        for key, value in definitions(rt).items():
            if key.startswith("signal ") or key not in self.definitions:
                continue
            if self.definitions[key] is not value:
                out.append(f"redefined {key}")
        with rt.lock:
            now = plan_states(rt, plans)
        out += [
            f"{name} restarted"
            for name, state in now.items()
            if name in self.plans and state.endswith(ENTRY) and not self.plans[name].endswith(ENTRY)
        ]
        return out


def definitions(rt: Runtime) -> dict[str, object]:
    signals = {d.name for d in rt.definitions()}
    defs: dict[str, object] = {f"signal {n}": True for n in signals}
    for n in rt.global_names():
        if n in signals or n.startswith("*"):
            continue
        try:
            defs[n] = rt.lookup(n)
        except GrlError:
            pass
    return defs


def plan_states(rt: Runtime, plans: list[str]) -> dict[str, str]:
    """Each running plan's state description."""
    out = {}
    for name in plans:
        try:
            if rt.running(name):
                out[name] = rt.plan_state(name)
        except GrlError:
            pass
    return out


def ends_in_definition(text: str) -> bool:
    """Whether the last form is a definition (whose value, a signal, is not news)."""
    try:
        forms = read_all(text, "<input>")
    except GrlError:
        return False
    head = getattr(forms[-1], "car", None) if forms else None
    return str(getattr(head, "name", "")).startswith("define")
