"""The GRL signal forms, installed into an Interpreter for one signal table.

Definitions (`define-signal`, `define-input`, `define-output`, `define-register`,
`define-signal-procedure`, `define-group-type`) are special forms: they bind the
global Scheme name to the table's `Cell`, so everything built from the name refers
to the cell and follows its redefinitions. The rest are procedures: state elements,
`lift`, groups and the built-in group types, and the clock signals.
"""

from __future__ import annotations

from grl.errors import GrlError, LinkError
from grl.reader.datum import UNSPECIFIED, Pair
from grl.scheme import Interpreter
from grl.scheme.compiler import SpecialForm, bad_syntax, items
from grl.scheme.primitives import RuntimeValue, fail, wrong_type
from grl.scheme.procedures import apply_procedure, is_procedure, resolve
from grl.scheme.scope import identifier_symbol, is_identifier
from grl.signals.lifting import as_signal, install_hooks, run_time_result, runtime_value
from grl.signals.signal import Cell, Clock, Computed, Field, Group, GroupType, Signal, StateElement
from grl.signals.table import SignalTable


def _named(fn, name: str, lo: int, hi: int | None):
    fn.scheme_name = name
    fn.arity = (lo, hi)
    return fn


def install(interp: Interpreter, table: SignalTable) -> dict[str, Clock]:
    """Add the GRL signal forms to `interp`; returns the clock signals by name."""
    install_hooks()

    def special(name: str, shape: str):
        def register(handler):
            interp.define(name, SpecialForm(name, handler, shape))
            return handler

        return register

    def proc(name: str, lo: int, hi: int | None = -1):
        def register(fn):
            interp.define(name, _named(fn, name, lo, lo if hi == -1 else hi))
            return fn

        return register

    def bind_cell(cell: Cell) -> None:
        interp.define(cell.name, cell)

    def definition_form(role: str, shape: str, need_value: bool):
        # (define-X name expr): evaluate expr while defining `name` (for state keys)
        def handler(c, form, scope, tail, span):
            parts = items(form, shape, span)
            if len(parts) not in ((3,) if need_value else (2, 3)) or not is_identifier(parts[1][0]):
                raise bad_syntax(form, shape, span)
            name = identifier_symbol(parts[1][0]).name
            value = (
                c.compile(parts[2][0], scope, False, parts[2][1] or span)
                if len(parts) == 3
                else None
            )

            def node(env):
                if value is None:  # (define-signal name): a declaration
                    cell = table.declare(name, role, span)
                    bind_cell(cell)
                    return cell
                try:
                    with table.defining(name):
                        v = resolve(value(env))
                except GrlError as e:
                    raise e.located(span) from None
                try:
                    definition = make_definition(role, name, v, span)
                except GrlError as e:
                    raise e.located(span) from None
                cell = table.define(name, definition, role, span)
                bind_cell(cell)
                return cell

            return node

        return handler

    def make_definition(role: str, name: str, v: object, span) -> object:
        if role == "input":
            from grl.signals.signal import Input

            return Input(name, runtime_value(v), span)
        if role == "register":
            return StateElement("register", (), runtime_value(v), ("register", name), span, name)
        if isinstance(v, RuntimeValue):
            return v
        if is_procedure(v):
            raise LinkError(
                f"define-{role} {name}: a procedure is not a signal "
                "(apply it to signals, or use lift)"
            )
        return as_signal(v)

    for role, shape in (
        ("signal", "(define-signal name [expression])"),
        ("input", "(define-input name default)"),
        ("output", "(define-output name expression)"),
        ("register", "(define-register name initial-value)"),
    ):
        interp.define(
            f"define-{role}",
            SpecialForm(f"define-{role}", definition_form(role, shape, role != "signal"), shape),
        )

    @special("define-signal-procedure", "(define-signal-procedure (name arg ...) body ...)")
    def _define_signal_procedure(c, form, scope, tail, span):
        # the same as define; the name is recorded on the procedure for messages
        parts = items(form, "(define-signal-procedure (name arg ...) body ...)", span)
        if len(parts) < 3 or type(parts[1][0]) is not Pair:
            raise bad_syntax(form, "(define-signal-procedure (name arg ...) body ...)", span)
        return c.compile(Pair(c.alias("define"), form.cdr, span), scope, tail, span)

    @special("define-group-type", "(define-group-type name field ...)")
    def _define_group_type(c, form, scope, tail, span):
        parts = items(form, "(define-group-type name field ...)", span)
        if len(parts) < 2 or not all(is_identifier(x) for x, _ in parts[1:]):
            raise bad_syntax(form, "(define-group-type name field ...)", span)
        names = [identifier_symbol(x).name for x, _ in parts[1:]]

        def node(env):
            define_group_type(names[0], tuple(names[1:]))
            return UNSPECIFIED

        return node

    group_types: dict[tuple, GroupType] = {}

    def define_group_type(name: str, fields: tuple, accessors: dict | None = None) -> GroupType:
        # the same definition again (a file loaded twice) is the same type, so groups
        # built before still fit the accessors made now
        gtype = group_types.setdefault((name, fields), GroupType(name, fields))

        def construct(*xs: object) -> Group:
            if len(xs) != len(fields):
                raise fail(
                    f"{name}: wrong number of arguments: expected exactly "
                    f"{len(fields)}, got {len(xs)}"
                )
            return Group(gtype, tuple(as_signal(x) if not isinstance(x, Signal) else x for x in xs))

        interp.define(name, _named(construct, name, len(fields), len(fields)))
        interp.define(
            f"{name}?",
            _named(lambda x: isinstance(x, Group) and x.gtype is gtype, f"{name}?", 1, 1),
        )
        for f in fields:
            acc = (accessors or {}).get(f, f"{name}-{f}")
            interp.define(acc, _named(_accessor(gtype, f, acc), acc, 1, 1))
        return gtype

    define_group_type(
        "behavior",
        ("activation-level", "motor-vector"),
        {"activation-level": "activation-level", "motor-vector": "motor-vector"},
    )
    define_group_type("rt-vector", ("rotation", "translation"))
    define_group_type("xy-vector", ("x", "y"))

    # --- state elements --------------------------------------------------------

    def state(kind: str, inputs: tuple, init: object) -> StateElement:
        return StateElement(
            kind, tuple(as_signal(x) for x in inputs), runtime_value(init), table.state_key()
        )

    proc("previous", 1, 2)(lambda x, init=False: state("previous", (x,), init))
    proc("integrator", 1, 2)(lambda x, init=0.0: state("integrator", (x,), init))
    proc("latch", 2, 3)(lambda v, g, init=False: state("latch", (v, g), init))
    proc("rising-edge", 1)(lambda b: state("rising-edge", (b,), False))
    proc("falling-edge", 1)(lambda b: state("falling-edge", (b,), False))
    proc("toggle", 1, 2)(lambda b, init=False: state("toggle", (b,), init))
    proc("true-time", 1)(lambda b: state("true-time", (b,), 0.0))

    @proc("lift", 1)
    def lift(f: object) -> object:
        if not is_procedure(f) and not callable(f):
            raise wrong_type("lift", "a procedure", f)
        name = (
            getattr(f, "name", None)
            or getattr(f, "scheme_name", None)
            or getattr(f, "__name__", None)
            or "lifted"
        )

        who = f"(lift {name})"
        if _is_scheme_procedure(f):
            # Scheme code sees Scheme data: a vector value is a list, and a list
            # it returns is a vector value again
            def every_cycle(*xs: object) -> object:
                r = apply_procedure(f, tuple(_to_scheme(x) for x in xs))
                return run_time_result(r, who, True)
        else:

            def every_cycle(*xs: object) -> object:  # a Python callable: values as they are
                return run_time_result(f(*xs), who, False)

        def lifted(*args: object) -> object:
            if any(isinstance(a, RuntimeValue) for a in args):
                return Computed(
                    "call", tuple(as_signal(a) for a in args), fn=every_cycle, name=None
                )
            return apply_procedure(f, args)

        return _named(lifted, f"lifted {name}", 0, None)

    clocks = {n: Clock((), n) for n in ("time", "dt", "cycle")}
    for n, clock in clocks.items():
        interp.define(n, clock)

    from grl.signals.vectors import install_vector_ops

    install_vector_ops(interp)
    return clocks


def _is_scheme_procedure(f: object) -> bool:
    return type(f).__name__ in ("Closure", "CaseLambda") or hasattr(f, "scheme_name")


def _to_scheme(x: object) -> object:
    return x.tolist() if hasattr(x, "tolist") and hasattr(x, "shape") else x


def _accessor(gtype: GroupType, field: str, name: str):
    def access(x: object) -> object:
        if isinstance(x, Group):
            if x.gtype is not gtype:
                raise fail(f"{name}: expected a {gtype.name}, got a {x.gtype.name}")
            return x.component(field)
        if isinstance(x, Signal):
            return Field(x, gtype, field)
        raise wrong_type(name, f"a {gtype.name}", x)

    return access


__all__ = ["install"]
