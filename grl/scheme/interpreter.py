"""The Interpreter: a global environment with the standard library, and the ways in.

    interp = Interpreter()
    interp.eval_string("(define (sq x) (* x x)) (sq 7)")   # → 49
    interp.load("prog.scm")

Each top-level form is compiled and then run before the next is read, so a macro
defined by one form is used by the next.
"""

from __future__ import annotations

import gc
import sys
from collections.abc import Iterator
from contextlib import contextmanager

from grl.errors import GrlError, SchemeError
from grl.reader.datum import UNSPECIFIED, MString, Pair, Symbol, list_to_python
from grl.scheme import (  # noqa: F401  # imported for their registrations: forms, procedures
    control,
    forms,
    forms_binding,
    forms_conditional,
    forms_derived,
    forms_syntax,
    lib,
    syntax_rules,
)
from grl.scheme.compiler import SPECIAL_FORMS, Compiler, FormRegistry
from grl.scheme.conditions import error_object
from grl.scheme.nodes import LIBRARY_SOURCES
from grl.scheme.primitives import PRIMITIVES, fail, wrong_type
from grl.scheme.procedures import TAIL_PRIMITIVES, ContinuationInvoked, Frame, resolve
from grl.scheme.scope import UNBOUND, GlobalCell, global_cell
from grl.source import Span, register_source


@contextmanager
def _existing_objects_frozen() -> Iterator[None]:
    """Every object that exists now left out of the cyclic collector's walks while the
    forms are evaluated (gc.freeze), and given back to it after (gc.unfreeze).

    The data just read (two objects or more per token, read with the collector paused,
    so all of them young) and the program built so far are not garbage, but each
    collection during the evaluation walked them again: 40% of the evaluation of a
    program of 10,000 signals. Unlike a paused collector, the garbage the forms make is
    still collected. Nothing is done when something else froze objects (a host that
    freezes after fork: unfreeze would give those back too) or the collector is off.
    """
    if gc.get_freeze_count() or not gc.isenabled():
        yield
        return
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()


RECURSION_LIMIT = 60000
"""Python frames allowed; deep non-tail Scheme recursion beyond it is a Scheme error."""

STACK_BYTES = 512 * 1024 * 1024
"""The C stack asked for, so that Python frames up to the limit cannot overflow it."""


def _allow_deep_recursion() -> None:
    """Raise Python's recursion limit as far as the C stack safely allows.

    A Python frame that recurses through C code (a builtin calling back into
    Python) costs C stack; past the stack's end the process would crash, so the
    limit is set from the stack size (about 1 KB of C stack per frame, measured),
    after raising the soft stack limit where the hard limit allows it. Threads
    started afterwards are given a stack of the same size (virtual memory only).
    """
    stack = 8 * 1024 * 1024
    try:
        import resource

        soft, hard = resource.getrlimit(resource.RLIMIT_STACK)
        want = STACK_BYTES if hard == resource.RLIM_INFINITY else min(STACK_BYTES, hard)
        if soft != resource.RLIM_INFINITY and soft < want:
            resource.setrlimit(resource.RLIMIT_STACK, (want, hard))
            soft = want
        stack = STACK_BYTES if soft == resource.RLIM_INFINITY else soft
    except (ImportError, ValueError, OSError):
        pass
    try:  # threads started from now on (a host's control loop) get the same stack
        import threading

        if threading.stack_size() < STACK_BYTES:
            threading.stack_size(STACK_BYTES)
    except (ValueError, RuntimeError):
        stack = min(stack, 8 * 1024 * 1024)
    limit = max(1000, min(RECURSION_LIMIT, stack // 2048))
    if sys.getrecursionlimit() < limit:
        sys.setrecursionlimit(limit)


class Environment:
    """A first-class environment (for `eval`): an interpreter's global one."""

    __slots__ = ("interpreter",)

    def __init__(self, interpreter: Interpreter) -> None:
        self.interpreter = interpreter

    def scheme_repr(self) -> str:
        return "#<environment>"


class Interpreter:
    """A Scheme with its own global environment.

    `syntax_only` makes one whose environment has only the syntactic keywords (what
    `null-environment` gives `eval`): no procedures at all.
    """

    def __init__(self, syntax_only: bool = False) -> None:
        _allow_deep_recursion()
        self.globals: dict[Symbol, GlobalCell] = {}
        for name, form in SPECIAL_FORMS.items():
            self.define(name, form)
        if not syntax_only:
            for name, prim in PRIMITIVES.items():
                self.define(name, prim)
            for name, tail_prim in TAIL_PRIMITIVES.items():
                self.define(name, tail_prim)
        self.compiler = Compiler(self.globals)
        self.environment = Environment(self)
        self._standard: dict[str, Environment] = {}  # made when first asked for
        if not syntax_only:
            REFLECTIVE.install(self, self)

    def standard_environment(self, kind: str) -> Environment:
        """The environment `(scheme-report-environment 5)` ("report") or
        `(null-environment 5)` ("null") gives: a separate global environment with the
        standard procedures and syntax, or the syntax alone; one of each per interpreter."""
        env = self._standard.get(kind)
        if env is None:
            env = self._standard[kind] = Interpreter(syntax_only=kind == "null").environment
        return env

    # --- the embedding API -----------------------------------------------------

    def eval_string(self, text: str, source: str = "<string>") -> object:
        """Read and evaluate every form of `text`; the value of the last one."""
        from grl.reader import read_located

        register_source(source, text)
        value: object = UNSPECIFIED
        data = read_located(text, source)
        with _existing_objects_frozen():
            for datum, span in data:
                value = self.eval_datum(datum, span)
        return value

    def load(self, path: str, library: bool = False) -> object:
        """Evaluate the file at `path`; the value of its last form. A `library`'s
        procedures report a mistake at the program's call of them (nodes.locate)."""
        from grl.reader import read_source

        try:
            text = read_source(path)
        except OSError as e:
            raise error_object(f"cannot read {path}: {e.strerror}", (), category="file") from None
        if library:
            LIBRARY_SOURCES.add(path)
        return self.eval_string(text, path)

    def eval_datum(self, datum: object, span: Span | None = None) -> object:
        """Compile and run one top-level form."""
        try:
            node, frame = self.compiler.compile_toplevel(datum, span)
            env: Frame = [None] * frame.size
            return resolve(node(env))
        except GrlError as e:  # raised where no call could place it (a signal if's arms)
            e.located(span)
            raise
        except RecursionError:
            raise fail("recursion too deep (the Scheme stack is exhausted)").located(span) from None
        except ContinuationInvoked:
            raise fail(
                "continuation invoked after its call/cc returned "
                "(this Scheme supports escaping continuations only)"
            ).located(span) from None

    def define(self, name: str, value: object) -> None:
        """Bind the global `name` to a Python value (a callable is a procedure)."""
        global_cell(self.globals, Symbol.intern(name)).value = value

    def lookup(self, name: str) -> object:
        """The value of the global `name`; a SchemeError if it is unbound."""
        cell = self.globals.get(Symbol.intern(name))
        if cell is None or cell.value is UNBOUND:
            raise fail(f"unbound variable: {name}")
        return cell.value

    def is_bound(self, name: str) -> bool:
        cell = self.globals.get(Symbol.intern(name))
        return cell is not None and cell.value is not UNBOUND

    def global_names(self) -> list[str]:
        """Every bound global name (for completion)."""
        return sorted(s.name for s, c in self.globals.items() if c.value is not UNBOUND)


# --- procedures that need the interpreter they run in ----------------------------------

REFLECTIVE = FormRegistry()
"""`eval`, `load` and the environments: procedures whose context is the Interpreter that
binds them (each interpreter binds its own)."""


def _environment_of(interp: Interpreter, env: object, proc: str) -> Interpreter:
    """The interpreter of the optional environment argument `env` (None: `interp`'s)."""
    if env is None:
        return interp
    if type(env) is not Environment:
        raise wrong_type(proc, "an environment", env, 2)
    return env.interpreter


def _report_version(proc: str, version: object) -> None:
    if type(version) is not int or version not in (5, 7):
        raise wrong_type(proc, "the report version 5 (or 7)", version)


@REFLECTIVE.procedure("eval", 1, 2)
def _eval(interp: Interpreter, expr: object, env: object = None) -> object:
    return _environment_of(interp, env, "eval").eval_datum(expr)


@REFLECTIVE.procedure("interaction-environment", 0, 0)
def _interaction_environment(interp: Interpreter) -> object:
    return interp.environment


@REFLECTIVE.procedure("environment", 0, None)
def _environment(interp: Interpreter, *specs: object) -> object:
    # every standard library is always present: any import set gives all of them
    for i, spec in enumerate(specs, 1):
        if type(spec) is not Pair or list_to_python(spec) is None:
            raise wrong_type("environment", "an import set such as (scheme base)", spec, i)
    return interp.standard_environment("report")


@REFLECTIVE.procedure("scheme-report-environment", 1, 1)
def _scheme_report_environment(interp: Interpreter, version: object) -> object:
    _report_version("scheme-report-environment", version)
    return interp.standard_environment("report")


@REFLECTIVE.procedure("null-environment", 1, 1)
def _null_environment(interp: Interpreter, version: object) -> object:
    _report_version("null-environment", version)
    return interp.standard_environment("null")


@REFLECTIVE.procedure("load", 1, 2)
def _load(interp: Interpreter, path: object, env: object = None) -> object:
    if type(path) is not MString:
        raise wrong_type("load", "a string", path, 1)
    target = _environment_of(interp, env, "load")
    try:
        target.load(path.s)
    except SchemeError:
        raise
    except GrlError as e:
        raise error_object(e.format(), (), category="read") from None
    return UNSPECIFIED
