"""What the incremental-path tests share (`from redefining import ...`: tests/compiler
has no __init__.py, so pytest puts it on sys.path): whether each redefinition took the
incremental path, as its step function says, and a runtime that never takes it."""

from __future__ import annotations

import grl.runtime.relinking as relinking
from grl import Runtime
from grl.compiler.change import Fallback


def refuse(linker, table):
    """grl.runtime.relinking's relink for a run of full relinks only (the baseline)."""
    raise Fallback("full relinks only (the baseline)")


def full_only(monkeypatch) -> None:
    monkeypatch.setattr(relinking, "relink", refuse)


def made_incrementally(monkeypatch) -> list:
    """For each step function an eval makes in a Runtime made from now on, in order: True
    if the incremental path made it, else why not (`StepFunction.incremental`,
    `why_full_relink`)."""
    made: list = []
    init = Runtime.__init__

    def init_watched(self, *args, **kwargs):
        init(self, *args, **kwargs)
        seen = [self.generation]

        def relinked(rt: Runtime) -> None:
            if rt.generation != seen[0]:  # an eval that defined nothing makes none
                seen[0] = rt.generation
                made.append(_made(rt))

        self.on_relink(relinked)

    monkeypatch.setattr(Runtime, "__init__", init_watched)
    return made


def _made(rt: Runtime) -> bool | str:
    step = rt.step_function
    return True if step.incremental else step.why_full_relink


class Taken(dict):
    """taken["incremental"]: how many redefinitions took the incremental path; `why`:
    the reasons of the others."""

    def __init__(self, made: list) -> None:
        super().__init__()
        self.made = made

    def __getitem__(self, key: str) -> int:
        assert key == "incremental"
        return sum(x is True for x in self.made)

    @property
    def why(self) -> list[str]:
        return [x for x in self.made if x is not True]
