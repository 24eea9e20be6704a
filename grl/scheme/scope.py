"""Compile-time environments: scopes, bindings, global cells and hygienic aliases.

Hygiene works by renaming. When a macro expands, every identifier its template
introduces becomes an `Alias` of the template's symbol, remembering the scope where
the macro was defined. An alias bound by the expansion (a `let` temporary) is a key
of its own in the scope, so it can never capture or shadow a user's variable of the
same name; an alias that is free in the expansion is looked up from the macro's
definition scope, so a user's local `if` or `list` cannot break the macro.
"""

from __future__ import annotations

from typing import TypeGuard

from grl.reader.datum import Pair, Symbol


class Unbound:
    """The value of a global cell that has no definition yet."""

    __slots__ = ()

    def __repr__(self) -> str:
        return "UNBOUND"


UNBOUND = Unbound()


class Unassigned:
    """The value of a letrec-bound variable before its initializer has run."""

    __slots__ = ()

    def __repr__(self) -> str:
        return "UNASSIGNED"


UNASSIGNED = Unassigned()


class GlobalCell:
    """A global variable: a box the compiled code reads `value` from."""

    __slots__ = ("name", "value")

    def __init__(self, name: Symbol, value: object = UNBOUND) -> None:
        self.name = name
        self.value = value

    def __repr__(self) -> str:
        return f"GlobalCell({self.name.name})"


class Alias:
    """An identifier introduced by a macro expansion (see the module docstring)."""

    __slots__ = ("name", "scope")

    def __init__(self, name: Symbol | Alias, scope: Scope) -> None:
        self.name = name
        self.scope = scope

    @property
    def symbol(self) -> Symbol:
        n = self.name
        while isinstance(n, Alias):
            n = n.name
        return n

    def __repr__(self) -> str:
        return f"Alias({self.symbol.name})"


Identifier = Symbol | Alias
"""A name in a program: a symbol, or an alias a macro expansion introduced."""


def is_identifier(x: object) -> TypeGuard[Identifier]:
    return type(x) is Symbol or type(x) is Alias


def identifier_symbol(x: Identifier) -> Symbol:
    return x if isinstance(x, Symbol) else x.symbol


def identifiers(xs: list[object]) -> list[Identifier] | None:
    """`xs` if every one of them is an identifier, else None."""
    out = [x for x in xs if is_identifier(x)]
    return out if len(out) == len(xs) else None


def strip(x: object) -> object:
    """syntax->datum: replace aliases by their symbols.

    Data without aliases (all data read from source) is returned as it is; other
    data is copied. Both walks keep track of the pairs and vectors they have seen,
    so a circular literal (`'#0=(a . #0#)`) is fine.
    """
    if type(x) is Alias:
        return x.symbol
    if (type(x) is not Pair and type(x) is not list) or not _has_alias(x):
        return x
    return _stripped_copy(x, {})


def _has_alias(x: object) -> bool:
    seen: set[int] = set()
    todo = [x]
    while todo:
        x = todo.pop()
        while True:
            if type(x) is Alias:
                return True
            if id(x) in seen:
                break
            if type(x) is Pair:
                seen.add(id(x))
                todo.append(x.car)
                x = x.cdr
            elif type(x) is list:
                seen.add(id(x))
                todo.extend(x)
                break
            else:
                break
    return False


def _stripped_copy(x: object, copies: dict[int, object]) -> object:
    """A copy of `x` without aliases; `copies` maps the pairs and vectors done so far."""
    if type(x) is Alias:
        return x.symbol
    if type(x) is list:
        done = copies.get(id(x))
        if done is not None:
            return done
        new: list[object] = [None] * len(x)
        copies[id(x)] = new
        for i, e in enumerate(x):
            new[i] = _stripped_copy(e, copies)
        return new
    if type(x) is not Pair:
        return x
    done = copies.get(id(x))
    if done is not None:
        return done
    spine: list[tuple[Pair, Pair]] = []  # (original, copy) along the cdrs
    p: object = x
    while type(p) is Pair and id(p) not in copies:
        q = Pair(None, None, p.span, p.car_span)
        copies[id(p)] = q
        spine.append((p, q))
        p = p.cdr
    for (_, q), (_, nxt) in zip(spine, spine[1:]):
        q.cdr = nxt
    spine[-1][1].cdr = _stripped_copy(p, copies)
    for orig, q in spine:
        q.car = _stripped_copy(orig.car, copies)
    return spine[0][1]


class FrameInfo:
    """The layout of one run-time frame: slot 0 is the parent frame."""

    __slots__ = ("size", "parent")

    def __init__(self, parent: FrameInfo | None) -> None:
        self.size = 1
        self.parent = parent

    def alloc(self) -> int:
        i = self.size
        self.size += 1
        return i


class LocalVar:
    """A lexical variable: a slot in a frame. `checked` variables (letrec and
    internal defines) are tested for use before initialization."""

    __slots__ = ("frame", "index", "name", "checked")

    def __init__(self, frame: FrameInfo, index: int, name: Symbol, checked: bool = False) -> None:
        self.frame = frame
        self.index = index
        self.name = name
        self.checked = checked


class Scope:
    """A compile-time scope: identifiers (symbols or aliases) to bindings.

    A binding is a LocalVar, or a macro/special form object for local syntax. The
    global scope has `frame` None and resolves through `globals`.
    """

    __slots__ = ("vars", "parent", "frame", "globals")

    def __init__(
        self,
        parent: Scope | None,
        frame: FrameInfo | None,
        globals: dict[Symbol, GlobalCell] | None = None,
    ) -> None:
        self.vars: dict[Identifier, object] = {}
        self.parent = parent
        self.frame = frame
        self.globals: dict[Symbol, GlobalCell] = (
            globals if globals is not None else (parent.globals if parent else {})
        )

    def bind(self, ident: Identifier, binding: object) -> None:
        self.vars[ident] = binding

    def new_var(self, ident: Identifier, checked: bool = False) -> LocalVar:
        frame = self.frame
        if frame is None:
            raise AssertionError("a variable bound in the global scope")  # only TopScope's
        v = LocalVar(frame, frame.alloc(), identifier_symbol(ident), checked)
        self.vars[ident] = v
        return v

    def lookup(self, ident: Identifier) -> object:
        """The binding of `ident`: a LocalVar, a syntax object, or a GlobalCell."""
        s: Scope | None = self
        while s is not None:
            b = s.vars.get(ident)
            if b is not None:
                return b
            s = s.parent
        if isinstance(ident, Alias):
            return ident.scope.lookup(ident.name)
        return global_cell(self.globals, ident)


def global_cell(globals: dict[Symbol, GlobalCell], name: Symbol) -> GlobalCell:
    cell = globals.get(name)
    if cell is None:
        cell = globals[name] = GlobalCell(name)
    return cell


def frame_depth(use: FrameInfo | None, target: FrameInfo) -> int:
    """How many parent links lead from a frame laid out as `use` to `target`'s."""
    depth = 0
    f = use
    while f is not target:
        if f is None:
            raise AssertionError("variable referenced outside its frame")
        f = f.parent
        depth += 1
    return depth
