"""The native step function (docs/c-backend.md, "Runtime(backend="c")"): a linked
program's C (every named signal in its outputs struct) compiled through `cffi` with the
system C compiler into a shared library, cached by a hash of what was compiled, and
wrapped as a callable with the Python step function's protocol,

    fn(inputs, state, t, dt, cycle) -> (values, next_state)

so that a Runtime runs it in place of the Python one. `values` and `next_state` are
light sequence views of C structs that decode a value when it is read: a boolean, an
integer, a float, a numpy array for a vector, None for a true-time's start (NaN in C).

A view owns its struct. The structs of the views a call returned are used again by a
later call once nobody else holds the view (the common case: a Runtime drops the
previous cycle's state and values when it commits the next), so a cycle allocates
nothing; a view somebody keeps (a history replay's, a test's) stays as it was."""

from __future__ import annotations

import logging
import os
import re
import struct
import sys
import threading
import warnings
from collections.abc import Callable, Iterator, Sequence
from operator import attrgetter
from typing import Any

import numpy as np

from grl.compiler.network import Node
from grl.compiler.step import StepFunction
from grl.errors import FallbackWarning, GrlError

from .build import PREFIX, check_compiler, load
from .program import CProgram, Field, Output, compile_program
from .types import CType, Refused

log = logging.getLogger("grl")

_DTYPES = {"bool": np.dtype(np.bool_), "int": np.dtype(np.int64), "real": np.dtype(np.float64)}


class CycleFailure(Exception):
    """A native cycle that stopped on an error: `node` is the signal that failed, so the
    Runtime's cycle error names it as it does for the Python step function."""

    def __init__(self, detail: str, node: Node | None) -> None:
        super().__init__(detail)
        self.node = node


# --- reading and writing the structs ---------------------------------------------------

Getter = Callable[[Any], object]
Setter = Callable[[Any, object], None]


def _getter(ffi: Any, path: str, t: CType, none_is_nan: bool = False) -> Getter:
    get = attrgetter(path)
    if t.shape:
        dtype = _DTYPES[t.kind]

        def vector(buf: Any) -> object:
            return np.frombuffer(ffi.buffer(get(buf)), dtype).copy()

        return vector
    if none_is_nan:

        def start(buf: Any) -> object:
            v = get(buf)
            return None if v != v else v

        return start
    return get


def _setter(ffi: Any, f: Field) -> Setter:
    name, t = f.name, f.ctype
    if t.shape:
        dtype, n = _DTYPES[t.kind], t.n

        def vector(buf: Any, v: object) -> None:
            a = np.ascontiguousarray(v, dtype)
            if a.shape != (n,):
                raise GrlError(f"{f.label} holds a vector of {n}, not of {a.size}")
            ffi.memmove(getattr(buf, name), a, a.nbytes)

        return vector
    convert: Callable[[Any], object] = {"bool": bool, "int": _exact, "real": float}[t.kind]
    nan = f.none_is_nan

    def scalar(buf: Any, v: object) -> None:
        setattr(buf, name, float("nan") if v is None and nan else convert(v))

    return scalar


def _exact(v: Any) -> int:
    if isinstance(v, float) and v.is_integer():
        return int(v)
    index = getattr(type(v), "__index__", None)
    if index is None:  # 2.5, "3": no integer (a TypeError, as int fields raise)
        raise TypeError(f"an integer is required, not {v!r}")
    return int(index(v))


def _leaves(root: object, out: Output, found: dict[int, tuple[str, CType]], path: str) -> None:
    """Values index → (the outputs struct path, type) of each leaf of a signal's root."""
    if isinstance(root, tuple):
        for r, o in zip(root[1], out.fields):
            _leaves(r, o, found, f"{path}.{o.cname}")
        return
    assert isinstance(root, int) and out.ctype is not None, out.name
    found[root] = (path, out.ctype)


class _View(Sequence[Any]):
    """A sequence of values decoded from a C struct when read."""

    __slots__ = ("buf", "_get")

    def __init__(self, buf: Any, get: list[Getter]) -> None:
        self.buf = buf
        self._get = get

    def __len__(self) -> int:
        return len(self._get)

    def __getitem__(self, i: Any) -> Any:
        if isinstance(i, slice):
            return [g(self.buf) for g in self._get[i]]
        return self._get[i](self.buf)

    def __iter__(self) -> Iterator[Any]:
        buf = self.buf
        return iter([g(buf) for g in self._get])

    def __repr__(self) -> str:
        return f"{type(self).__name__}({list(self)!r})"


class Values(_View):
    """The values of one native cycle, indexed as the Python step function's."""

    __slots__ = ()


class State(_View):
    """A committed state of a native step function: one item per state slot, in slot
    order; writable (a start or stop of a plan, a host's state write)."""

    __slots__ = ("owner",)

    def __init__(self, buf: Any, get: list[Getter], owner: NativeStep) -> None:
        super().__init__(buf, get)
        self.owner = owner

    def __setitem__(self, j: int, v: object) -> None:
        self.owner.set_slot[j](self.buf, v)


def _no_refcount(x: object) -> int:
    return 1 << 30  # no reference counts (not CPython): never reuse, allocate


_refs: Callable[[object], int] = getattr(sys, "getrefcount", _no_refcount)


class NativeStep:
    """The native step function of one linked program, callable as its Python one."""

    def __init__(self, step: StepFunction, program: CProgram, module: Any) -> None:
        ffi, lib = module.ffi, module.lib
        self.ffi, self.lib, self.program = ffi, lib, program
        self.python = step.fn  # the Python step function it stands in for
        self.network = step.network
        self._step = lib.grl_native_step
        self.get_slot = [_getter(ffi, f.name, f.ctype, f.none_is_nan) for f in program.state]
        self.set_slot = [_setter(ffi, f) for f in program.state]
        found: dict[int, tuple[str, CType]] = {}
        by_name = {o.name: o for o in program.outputs}
        for name, root in step.roots.items():
            _leaves(root, by_name[name], found, by_name[name].cname)
        size = max(found, default=-1) + 1
        self.get_value: list[Getter] = [_missing] * size
        for i, (path, t) in found.items():
            self.get_value[i] = _getter(ffi, path, t)

    def function(self) -> Callable[..., tuple[Values, State]]:
        """The step function itself: `fn(inputs, state, t, dt, cycle) -> (values,
        next_state)`, for any caller and thread: one call at a time (a lock: the call's
        structs are the function's), its inputs loaded at every call."""
        changed = [True]
        cycle_of = self.own(changed)
        lock = threading.Lock()
        acquire, release = lock.acquire, lock.release

        def native(
            inputs: Sequence[Any], state: Sequence[Any], t: float, dt: float, cycle: int
        ) -> tuple[Values, State]:
            acquire()
            try:
                changed[0] = True
                return cycle_of(inputs, state, t, dt, cycle)
            finally:
                release()

        native.native = self  # type: ignore[attr-defined]
        return native

    def own(self, changed: list[bool]) -> Callable[..., tuple[Values, State]]:
        """The entry of one caller that serializes its own calls (a Runtime's cycles,
        under its lock), with the protocol of `function()` and structs of its own: no
        lock, and the inputs loaded only when `changed[0]` is true (the caller sets it
        when its input sequence changed; the call clears it). A Runtime's tick costs the
        C, not the glue (issue 29's 1,000-signal figure)."""
        me, ffi, c_step = self, self.ffi, self._step
        inputs_buf = ffi.new(f"{PREFIX}_inputs *")
        getattr(self.lib, f"{PREFIX}_default_inputs")(inputs_buf)
        load_inputs = _input_loader(ffi, self.program.inputs, inputs_buf)
        last: list[object] = [None] * len(self.program.inputs)  # the vectors loaded last
        scratch = ffi.new(f"{PREFIX}_state *")  # a state loaded from a sequence
        getattr(self.lib, f"{PREFIX}_init")(scratch)
        # the (values, next state) pairs returned by the last two calls
        ring: list[tuple[Values, State] | None] = [None, None]
        get_slot, get_value, load_state = self.get_slot, self.get_value, self._load_state
        refs = _refs
        state_t, outputs_t = ffi.typeof(f"{PREFIX}_state *"), ffi.typeof(f"{PREFIX}_outputs *")
        new = ffi.new

        def native(
            inputs: Sequence[Any], state: Sequence[Any], t: float, dt: float, cycle: int
        ) -> tuple[Values, State]:
            if changed[0]:
                changed[0] = False  # before loading: a change made meanwhile is seen next time
                try:
                    load_inputs(inputs, last)
                except (TypeError, ValueError, OverflowError, struct.error) as e:
                    changed[0] = True
                    last[:] = [None] * len(last)
                    raise _input_error(me.program.inputs, inputs, e) from None
            if type(state) is State and state.owner is me:
                src = state.buf
            else:
                src = load_state(state, scratch)
            # the structs of the views returned the call before last, if nobody holds
            # them now: only the pair (2 with getrefcount's argument); else new ones
            pair = ring[0]
            if pair is None or refs(pair[0]) != 2 or refs(pair[1]) != 2:
                pair = (Values(new(outputs_t), get_value), State(new(state_t), get_slot, me))
            err = c_step(src, pair[1].buf, inputs_buf, pair[0].buf, t, dt, cycle)
            if err:
                raise me.failure(err, (inputs, list(state), t, dt, cycle))
            ring[0] = ring[1]
            ring[1] = pair
            return pair

        native.native = me  # type: ignore[attr-defined]
        return native

    def _load_state(self, state: Sequence[Any], buf: Any) -> Any:
        if len(state) != len(self.set_slot):
            raise GrlError(f"a state of {len(state)} slots for a program of {len(self.set_slot)}")
        for setter, v in zip(self.set_slot, state):
            setter(buf, v)
        return buf

    def failure(self, err: int, call: tuple[Any, ...]) -> Exception:
        """The error of a cycle the C stopped with error `err`: the Python step function's
        own, run on the same `call` (its message names the values: `(sqrt -4) is the
        complex number +2i`, where C's text is a constant), else C's."""
        try:
            self.python(*call)
        except Exception as e:  # the cycle's error, as Python gives it
            return e
        text = self.ffi.string(getattr(self.lib, f"{PREFIX}_error")(err)).decode()
        where, detail, label = _parts(text)
        node = next(
            (n for n in self.network.nodes if n.label == label and str(n.span or "") == where),
            None,
        )
        return CycleFailure(detail, node)


def _missing(buf: Any) -> object:
    return None  # a value index no named signal reads (a chunk's export)


def _parts(text: str) -> tuple[str, str, str]:
    """An error's text `file:line:col: message (in label)` as its three parts."""
    m = re.fullmatch(r"(?:(.*?:\d+:\d+): )?(.*) \(in (.*)\)", text, re.S)
    if m is None:
        return "", text, ""
    return m.group(1) or "", m.group(2), m.group(3)


def _input_loader(
    ffi: Any, fields: list[Field], s: Any
) -> Callable[[Sequence[Any], list[Any]], None]:
    """A function writing a cycle's inputs (a sequence in the network's input order)
    into the inputs struct `s`: the scalars of each run of them between vectors in one
    `struct.pack_into` (a field set through cffi costs as much as the whole run; the
    format checks as cffi does: an integer field takes no float, a boolean one a bool, 0
    or 1); a vector copied when it is not the array written last time (the runtime's
    inputs are its own arrays, never changed in place: set_input copies)."""
    lines = ["def load(v, last):"]
    env: dict[str, Any] = {
        "memmove": ffi.memmove,
        "contiguous": np.ascontiguousarray,
        "s": s,
        "b": ffi.buffer(s),  # made once: a buffer costs more than packing four numbers
        "truth": _truth,
    }
    run: list[tuple[int, Field]] = []  # the scalars since the last vector

    def pack() -> None:
        if not run:
            return
        fmt, at = "=", ffi.offsetof(f"{PREFIX}_inputs", run[0][1].name)
        start = at
        for _, f in run:
            offset = ffi.offsetof(f"{PREFIX}_inputs", f.name)
            fmt += "x" * (offset - at) + _PACK[f.ctype.kind]
            at = offset + struct.calcsize("=" + _PACK[f.ctype.kind])
        k = len(env)
        env[f"p{k}"] = struct.Struct(fmt).pack_into
        args = [
            f"(v[{i}] if v[{i}].__class__ is bool else truth(v[{i}]))"
            if f.ctype.kind == "bool"
            else f"v[{i}]"
            for i, f in run
        ]
        if len(run) == len(fields) and all(f.ctype.kind != "bool" for _, f in run):
            args = ["*v"]  # every input a number: the sequence unpacked whole
        lines.append(f"    p{k}(b, {start}, " + ", ".join(args) + ")")
        run.clear()

    for i, f in enumerate(fields):
        if not f.ctype.shape:
            run.append((i, f))
            continue
        pack()
        dtype = _DTYPES[f.ctype.kind]
        env[f"d{i}"] = dtype
        nbytes = f.ctype.n * dtype.itemsize
        lines += [
            f"    a = v[{i}]",
            f"    if a is not last[{i}]:",
            f"        c = contiguous(a, d{i})",
            f"        if c.nbytes != {nbytes}: raise ValueError('a vector of ' + str(c.size))",
            f"        memmove(s.{f.name}, c, {nbytes})",
            f"        last[{i}] = a",
        ]
    pack()
    if len(lines) == 1:
        lines.append("    pass")
    exec(compile("\n".join(lines) + "\n", "<grl native inputs>", "exec"), env)
    load: Callable[[Sequence[Any], list[Any]], None] = env["load"]
    return load


_PACK = {"bool": "?", "int": "q", "real": "d"}  # as the native build's C types: double reals


def _truth(v: Any) -> bool:
    """A boolean field's value as cffi takes one: a bool, a numpy bool, 0 or 1 (struct's
    `?` takes anything by its truth)."""
    if isinstance(v, np.bool_):
        return bool(v)
    index = getattr(type(v), "__index__", None)
    if index is not None and index(v) in (0, 1):
        return bool(index(v))
    raise TypeError(f"a boolean is required, not {v!r}")


def _input_error(fields: list[Field], inputs: Sequence[Any], e: Exception) -> GrlError:
    for f, v in zip(fields, inputs):
        kind = {"bool": "a boolean", "int": "a 64-bit integer", "real": "a number"}[f.ctype.kind]
        if f.ctype.shape:
            kind = f"a vector of {f.ctype.n} " + kind.split(" ", 1)[1] + "s"
        try:
            _setter_check(f, v)
        except (TypeError, ValueError, OverflowError):
            where = f" (defined at {f.where})" if f.where else ""
            why = (
                ": its initial value is an integer (define it with 3.0, not 3, for any number)"
                if f.ctype.kind == "int" and not f.ctype.shape
                else ""
            )
            return GrlError(
                f"input {f.label}{where}: the C back end holds {kind} here, not {v!r}{why}"
            )
    return GrlError(f"the inputs did not go into C: {e}")


def _setter_check(f: Field, v: Any) -> None:
    t = f.ctype
    if t.shape:
        a = np.ascontiguousarray(v, _DTYPES[t.kind])
        if a.shape != (t.n,):
            raise ValueError(a.shape)
    elif t.kind == "int":  # as cffi takes an integer field: no float, even -0.0 or 2.0
        if isinstance(v, (float, np.floating)):
            raise TypeError(v)
        x = _exact(v)
        if not -(1 << 63) <= x < (1 << 63):
            raise OverflowError(x)
    elif t.kind == "real":
        float(v)
    else:
        _truth(v)


def native_step(step: StepFunction) -> Callable[..., tuple[Values, State]]:
    """The native step function of `step`'s program (compiled, or from the cache), its
    NativeStep at `.native`. Raises Refused for a program the C back end does not
    compile, a GrlError when it cannot be built."""
    program = compile_program(step, PREFIX, every_signal=True)
    return NativeStep(step, program, load(program)).function()


class Backend:
    """A Runtime's C back end (`Runtime(backend="c")`): each new step function's `fn`
    replaced by its native one, or, for a program the back end refuses, the Python one
    kept for the whole program, said once (a FallbackWarning, and the logger `grl` at
    WARNING) when the program falls back, not again at each redefinition while it
    stays refused. Made without a C compiler, a GrlError."""

    def __init__(self, inputs_changed: list[bool]) -> None:
        check_compiler()
        self.inputs_changed = inputs_changed  # the Runtime's: set when its inputs change
        self.refused: str | None = None  # why the running program runs on Python
        self._tried: StepFunction | None = None  # the last step function installed

    def install(self, step: StepFunction) -> None:
        """Make `step` native (a transaction asks before taking the Runtime's lock, and
        `_link` again, which then finds it done)."""
        if step is self._tried:
            return
        self._tried = step
        try:
            program = compile_program(step, PREFIX, every_signal=True)
        except Refused as e:
            where = f"{e.span}: " if e.span is not None else ""
            self._fall_back(where + e.sentence().replace("the C back end cannot compile ", ""))
            return
        except Exception as e:  # a bug in the C back end: the program still runs
            self._fall_back(f"{type(e).__name__}: {e} (a bug in grl's C back end)")
            return
        native = NativeStep(step, program, load(program))
        if self.refused is not None:
            log.info("the C back end compiles the program again: it runs native")
            self.refused = None
        step.fn = native.function()
        step.own = native.own(self.inputs_changed)

    def _fall_back(self, why: str) -> None:
        if self.refused is None:
            text = f"the C back end cannot compile this program: {why}; it runs on Python"
            log.warning("%s", text, extra={"grl_fallback": True})
            warnings.warn(text, FallbackWarning, stacklevel=_outside_grl())
        self.refused = why


def _outside_grl() -> int:
    """The stack level of the first caller outside the grl package (the host's load or
    eval), for a warning to name the host's line."""
    here = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    frame, level = sys._getframe(1), 2
    while frame.f_back is not None and frame.f_code.co_filename.startswith(here):
        frame, level = frame.f_back, level + 1
    return level
