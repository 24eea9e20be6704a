"""The new step function of a transaction: only the changed definitions relinked and
their chunks recompiled when that is sure to give what the full work gives
(grl/compiler/incremental.py), else a full link and generation, whose reason the step
function keeps (`why_full_relink`) and the logger `grl` says at DEBUG."""

from __future__ import annotations

import gc
import logging
from collections.abc import Iterator
from contextlib import contextmanager

from grl.compiler.change import Change, Fallback
from grl.compiler.generate import generate
from grl.compiler.incremental import Linker, relink
from grl.compiler.rebuild import regenerate
from grl.compiler.step import StepFunction
from grl.signals.signal import Clock
from grl.signals.table import SignalTable

log = logging.getLogger("grl")


def new_step_function(
    running: StepFunction,
    linker: Linker | None,
    table: SignalTable,
    clocks: dict[str, Clock],
) -> tuple[StepFunction, Change | None, Linker | None]:
    """The step function of `table` after a transaction, from the `running` one and
    its `linker`; the Change to commit or roll back (None after a full link) and the
    linker of the new network."""
    with _collector_paused():
        try:
            net, change = relink(linker, table)
            try:
                return regenerate(running, net, change), change, linker
            except BaseException:
                change.rollback()
                raise
        except Fallback as e:  # the full work; why, for grl show --why-full-relink
            why = e.reason
            log.debug("full relink: %s", why)
        linker = Linker(table, clocks)
        step = generate(linker.link())
        step.why_full_relink = why
        return step, None, linker


@contextmanager
def _collector_paused() -> Iterator[None]:
    """The cyclic garbage collector paused while a network is linked and generated: it
    makes many objects and none is garbage yet (about 10% of a full link)."""
    collecting = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if collecting:
            gc.enable()
