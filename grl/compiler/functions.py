"""The assembly's functions written and compiled: the step function, its chunks and
its groups (assemble.py shows their shape), each function's text made anew only where
it changed and compiled only where its text is new (`Assembly.compiled` keeps the code
by text), bound to the assembly's namespace; and where each value is in the list the
step function returns (`global_index`)."""

from __future__ import annotations

import builtins
import itertools
import linecache
import types
import warnings

from grl.source import register_source, text_lines

from .assembly import Assembly, Chunk, Group, Line

HEAD = "__in, __st, __t, __dt, __cycle"
"""The step function's parameters, which every chunk and group function takes too."""
_codes = itertools.count(1)


def group_uses(g: Group) -> set[str]:
    return set().union(*(b.uses for b in g.blocks))


def build(
    a: Assembly,
    head_lines: list[str],
    filename: str,
    dirty: set[int] | None = None,
    dirty_groups: set[int] | None = None,
) -> tuple[object, str, list[tuple[int, list, types.CodeType]]]:
    """Texts of the changed functions, compiled (or taken from `a.compiled`); the step
    function bound to `a.ns`, the whole source, and where each function starts."""
    if a.grouping.uses is None:
        a.grouping.uses = (
            set().union(*(b.uses for b in a.grouping.blocks)) if a.grouping.blocks else set()
        )
    uses = a.grouping.uses
    assert uses is not None  # found by build
    before = ["    __w = []"] if "__w" in uses else []
    after = ["    for __j, __v in __w:", "        __nx[__j] = __v"] if "__w" in uses else []
    if not a.chunking.chunked:
        parts, names = _one_function(a, head_lines, before, after)
    else:
        parts, names = _chunked(a, head_lines, before, after, dirty, dirty_groups)
    return _compile_parts(a, filename, parts, names)


def _one_function(a: Assembly, head_lines: list[str], before: list[str], after: list[str]):
    """The program as one function (a short one): its text, lines and Lines; its name."""
    uses = a.grouping.uses
    assert uses is not None  # found by build
    parts: list[tuple[str, list, list]] = []  # (text, its lines, the Line of each or None)
    if "__now" in uses:
        before.append("    __now = __t * 1000.0")
    elements = [line for b in a.grouping.blocks for line in b.lines]
    lines = [*a.chunking.chunks[0].lines, *a.tail, *[None] * len(before), *elements]
    lines += [None] * len(after)
    body = [line.text() for line in a.chunking.chunks[0].lines]
    ret = _values_code(a.tail_values)
    rest = [line.text() for line in [*a.tail]] + before
    rest += [line.text() for line in elements] + after
    text = "\n".join([*head_lines, *body, *rest, f"    return {ret}, {a.nx}"]) + "\n"
    parts.append((text, text_lines(text), [None] * len(head_lines) + lines + [None]))
    names = ["__grl_step"]
    return parts, names


def _chunked(a: Assembly, head_lines, before, after, dirty, dirty_groups):
    """The step function, its chunks and its groups: each one's text (made anew if it is
    `dirty`), lines and Lines; their names."""
    uses = a.grouping.uses
    assert uses is not None  # found by build
    parts: list[tuple[str, list, list]] = []  # (text, its lines, the Line of each or None)
    offsets, at = [], 0
    for c in a.chunking.chunks:
        offsets.append(at)
        at += len(c.exports)
    a.roots_offsets = offsets
    main = [head_lines[0]]
    for k, c in enumerate(a.chunking.chunks):
        if dirty is None or k in dirty or not c.text:
            c.reads = _reads(c.imports)
            c.text = _chunk_text(k, c)
            c.nlines = text_lines(c.text)
            c.map = [None] * (1 + len(c.imports) + len(c.loads)) + c.lines + [None]
        main.append(f"    __r{k} = __c{k}({HEAD}{c.reads})")
    main += [f"    {x} = __r{j}[{i}]" for x, (j, i) in a.chunking.tail_imports.items()]
    known: list = [None] * len(main) + a.chunking.tail_loads
    w = ", __w" if "__w" in uses else ""
    for k, g in enumerate(a.grouping.groups):
        if dirty is None or not g.text or k in (dirty_groups or ()):
            _group_text(a, k, g, w)
    calls = (
        before
        + [
            f"    __g{k} = __e{k}({HEAD}, __nx{w}{g.reads})"
            for k, g in enumerate(a.grouping.groups)
        ]
        + after
    )
    # one list of every chunk's and group's values: no tuple built from them again
    spread = ", ".join(
        [
            *(f"*__r{k}" for k in range(len(a.chunking.chunks))),
            *(f"*__g{k}" for k in range(len(a.grouping.groups))),
            *a.tail_values,
        ]
    )
    ret = "\n".join(calls) + ("\n" if calls else "") + f"    return [{spread}], {a.nx}\n"
    parts.append(_step_text(a, "\n".join(main) + "\n", ret, known, len(calls)))
    parts += [(c.text, c.nlines, c.map) for c in a.chunking.chunks]
    parts += [(g.text, g.nlines, g.map) for g in a.grouping.groups]
    names = ["__grl_step", *(f"__c{k}" for k in range(len(a.chunking.chunks)))]
    names += [f"__e{k}" for k in range(len(a.grouping.groups))]
    return parts, names


def _step_text(
    a: Assembly, prefix: str, ret: str, known: list, ncalls: int
) -> tuple[str, list, list]:
    """The step function's text, lines and Lines: `prefix` (its chunk calls and what
    it reads of them), its loads and tail, and `ret` (its group calls and its return).
    The loads and the tail (the aliases and next state: most of the step function of a
    program with many plans) are the same lists on the incremental path: their text is
    made once (kept in `a.main`), the function's if the rest is the same too."""
    kept = a.main
    if kept is None or kept[0] is not a.tail or kept[1] is not a.chunking.tail_loads:
        rest = "".join(f"{line.text()}\n" for line in [*a.chunking.tail_loads, *a.tail])
        kept = (a.tail, a.chunking.tail_loads, rest, None, None)
    if kept[3] != prefix + ret:
        text = prefix + kept[2] + ret
        tail_map = [None] * (ncalls + 1)
        made = (text, text_lines(text), known + a.tail + tail_map)
        kept = (*kept[:3], prefix + ret, made)
    a.main = kept
    return kept[4]


def _compile_parts(a: Assembly, filename: str, parts: list, names: list[str]):
    """Each function compiled (or its code taken from `a.compiled`), bound to `a.ns`; the
    step function, the whole source, and where each function starts."""
    compiled: dict[str, types.CodeType] = {}
    source = "".join(text for text, _, _ in parts)
    every: list[str] = []
    for _, nl, _ in parts:
        every += nl
    register_source(filename, source, every)
    first, where = 1, []
    a.ns.setdefault("__builtins__", builtins)  # what exec() would give the code
    for name, (text, nl, lines) in zip(names, parts):
        code = a.compiled.get(text)
        if code is None:
            # each function's code under a name of its own, which linecache knows: kept
            # for later step functions as it is, wherever their source puts its text
            own = f"<grl code {next(_codes)}>"
            code = _compile(text, own)
            register_source(own, text, nl)
        compiled[text] = code
        a.ns[name] = types.FunctionType(code, a.ns, name)
        where.append((first, lines, code))
        first += len(lines)
    for text, code in a.compiled.items():  # code no longer used: linecache forgets it
        if text not in compiled:
            linecache.cache.pop(code.co_filename, None)
    a.compiled = compiled  # only what the current functions use
    return a.ns["__grl_step"], source, where


def _group_text(a: Assembly, k: int, g: Group, w: str) -> None:
    """Group k's function: what it reads of the chunks, its own loads, the other loads it
    reads (read again), its aliases, `__now` if its code reads it, its elements' lines,
    and the values it returns."""
    lines = g.lines()
    own = {line.local for line in g.own}
    again: dict[str, Line] = {}
    for line in lines:
        for x in line.read():
            if x in a.chunking.loads and x not in own:
                again.setdefault(x, a.chunking.loads[x])
    g.reads = _reads(g.imports)
    out = [f"def __e{k}({HEAD}, __nx{w}{g.reads}):"]
    out += [f"    {x} = __r{j}[{i}]" for x, (j, i) in g.imports.items()]
    out += [f"    {line.code}  # {line.label} (read again)" for line in again.values()]
    out += [line.text() for line in [*g.own, *g.aliases]]
    g.map = [None] * (len(out) - len(g.own) - len(g.aliases)) + [*g.own, *g.aliases]
    if "__now" in group_uses(g):
        out.append("    __now = __t * 1000.0")
        g.map.append(None)
    out += [line.text() for line in lines]
    g.map += [*lines, None]
    out.append(f"    return ({', '.join(g.exports)},)" if g.exports else "    return ()")
    g.text = "\n".join(out) + "\n"
    g.nlines = text_lines(g.text)


def _reads(imports: dict[str, tuple[int, int]]) -> str:
    return "".join(f", __r{j}" for j in sorted({j for j, _ in imports.values()}))


def global_index(a: Assembly) -> list[int]:
    """Value index → its place in the values tuple the step function returns."""
    if not a.chunking.chunked:
        return [p for _, p in a.values]
    total = sum(len(c.exports) for c in a.chunking.chunks)
    goffsets = []
    for g in a.grouping.groups:
        goffsets.append(total)
        total += len(g.exports)
    offsets = a.roots_offsets
    return [
        offsets[k] + p if k >= 0 else total + p if k == -1 else goffsets[-2 - k] + p
        for k, p in a.values
    ]


def _chunk_text(k: int, c: Chunk) -> str:
    out = [f"def __c{k}({HEAD}{c.reads}):"]
    out += [f"    {x} = __r{j}[{i}]" for x, (j, i) in c.imports.items()]
    out += [f"    {line.code}  # {line.label} (read again)" for line in c.loads]
    out += [line.text() for line in c.lines]
    returned = [x or "None" for x in c.exports]
    out.append(f"    return ({', '.join(returned)},)" if returned else "    return ()")
    return "\n".join(out) + "\n"


def _values_code(values: list[str]) -> str:
    return f"({', '.join(values)}{',' if len(values) == 1 else ''})"


def _compile(text: str, filename: str) -> types.CodeType:
    with warnings.catch_warnings():  # `5 is not False`: right, but Python warns
        warnings.simplefilter("ignore", SyntaxWarning)
        module = compile(text, filename, "exec")
    return next(c for c in module.co_consts if isinstance(c, types.CodeType))
