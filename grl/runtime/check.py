"""`grl check`: every independent error of a program, not only the first.

The file is evaluated form by form in one transaction of a scratch Runtime; a form that
fails is reported and evaluation goes on. Then the network is linked again and again:
each link error is reported and the definition it belongs to is taken out, until the
rest links. A definition that fails only because one it uses failed (an unbound name,
a signal declared but never defined, a call of an action that is not defined) is a
dependent: it is taken out too, but not reported again.
"""

from __future__ import annotations

import re
from typing import Any

from grl.errors import GrlError, LinkError, ProgramExit
from grl.reader import read_located, read_source
from grl.reader.datum import Pair, Symbol
from grl.scheme import SchemeExit
from grl.source import Span

from .runtime import Runtime

MAX_LINK_ERRORS = 100
_NAMED = re.compile(
    r"^(?:unbound variable: (\S+)|(\S+) is declared but never defined"
    r"|(\S+) is not defined)"
)


def check_program(path: str) -> tuple[Runtime, list[GrlError]]:
    """The scratch Runtime with what linked, and the program's errors in source order.

    Raises OSError when the file cannot be read (the caller words it)."""
    rt = Runtime()
    forms = read_located(read_source(path), path)
    failed: set[str] = set()
    errors: list[GrlError] = []
    rt.table.begin()
    for datum, span in forms:
        try:
            rt.interp.eval_datum(datum, span)
        except SchemeExit as e:  # (exit N) while checking: the program's own status
            raise ProgramExit(e.code, e.emergency) from None
        except GrlError as e:
            if not _dependent(e, failed):
                errors.append(e)
            failed.update(_defined_names(datum))
    _take_out(rt, failed)
    for _ in range(MAX_LINK_ERRORS):
        try:
            rt._link(rt.table.take_requests())
            break
        except LinkError as e:
            name = e.definition or _form_name(forms, e.span)
            if not _dependent(e, failed):
                errors.append(e)
            if name is None or name in failed:
                break  # nothing left to take out: report what there is
            failed.add(name)
            _take_out(rt, {name})
        except GrlError as e:  # a top-level start of something that failed, say
            if not _dependent(e, failed):
                errors.append(e)
            break
    rt.table.commit()
    errors.sort(key=lambda e: _place(e.span))
    return rt, errors


def _dependent(e: GrlError, failed: set[str]) -> bool:
    m = _NAMED.match(e.message)
    return m is not None and next(g for g in m.groups() if g) in failed


def _take_out(rt: Runtime, names: set[str]) -> None:
    # out of the table, and undefined: a definition built on the cell now fails to
    # link as "declared but never defined", which marks it a dependent
    for name in names:
        cell = rt.table.cells.pop(name, None)
        if cell is not None:
            cell.definition = None


def _defined_names(datum: object) -> list[str]:
    """The global names a top-level form defines: `(define-X name ...)`,
    `(define-action (name ...) ...)`, `(define (f ...) ...)`."""
    if type(datum) is not Pair or not isinstance(datum.car, Symbol):
        return []
    if not datum.car.name.startswith("define") or type(datum.cdr) is not Pair:
        return []
    target = datum.cdr.car
    while type(target) is Pair:  # (define ((curried a) b) ...) too
        target = target.car
    return [target.name] if isinstance(target, Symbol) else []


def _form_name(forms: list[Any], span: Span | None) -> str | None:
    """The name defined by the top-level form whose text holds `span`."""
    if span is None:
        return None
    for datum, fspan in forms:
        if (
            fspan.source == span.source
            and (fspan.line, fspan.col) <= (span.line, span.col)
            and (span.line, span.col) < (fspan.end_line, fspan.end_col)
        ):
            names = _defined_names(datum)
            return names[0] if names else None
    return None


def _place(span: Span | None) -> tuple[Any, ...]:
    return (0, "", 0, 0) if span is None else (1, span.source, span.line, span.col)
