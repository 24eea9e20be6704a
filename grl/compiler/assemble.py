"""Assembly: the generated lines → the step function, compiled in chunks.

A small program is one function, as the module docstring of generate.py shows. A
larger one is cut into chunk functions of about CHUNK node lines, called in order by
the step function, so that a redefinition recompiles only the chunks whose text
changed (incremental.py); the step function keeps the tail (next state, aliases):

    def __grl_step(__in, __st, __t, __dt, __cycle):
        __r0 = __c0(__in, __st, __t, __dt, __cycle)
        __r1 = __c1(__in, __st, __t, __dt, __cycle, __r0)
        s151 = __r1[0]                  # what the next state and aliases read
        __u3 = __integrate(__st[3], __st[4], s151 * __dt)  # i: next state ...
        __v7 = s151                     # alias  robot.grl:20:1
        return [*__r0, *__r1, __v7], [s151, __u3[0], __u3[1], ...]

    def __c1(__in, __st, __t, __dt, __cycle, __r0):
        s140 = __r0[17]                 # what it reads of an earlier chunk
        s151 = s140 + s149              # x  robot.grl:12:1
        ...
        return (s151, ...)              # the named signals and what others read

A chunk returns its named signals (the values are the chunks' tuples one after the
other, in one list) and the locals a later chunk or the step function itself reads.
A load (`s4 = __in[0]`, `s9 = __st[3]`: neither is written during a cycle) is not
returned but read again where it is read, in the step function (its line, with its
comment) and in each chunk that reads it (a copy, "(read again)").

The elements' code (actions, plans: one Block each) is cut into group functions of
about ECHUNK lines, called after the tail with the next state; a group reads each load
that it is the first to read (the step function does not) and returns the values
among them, with their aliases; the step function is then small, which made its cycle
faster (docs/benchmarks.md), and a redefined element's group is all that is compiled:

        __nx = __st[:]
        __g0 = __e0(__in, __st, __t, __dt, __cycle, __nx, __r0)
        return [*__r0, *__r1, *__g0, ...], __nx

    def __e0(__in, __st, __t, __dt, __cycle, __nx, __r0):
        s2 = __r0[0]                    # a signal it reads
        s13 = __st[2]                   # drive trigger  robot.grl:9:1
        __v7 = s13                      # drive.activation-level  robot.grl:9:1
        # action drive
        if s13 is not False: ...
        return (__v7,)

Compiled code is kept by the function's text, under a file name of its own (so it
needs no change when the source around it moves); the step function maps a frame's
code and line to the node it computes (`StepFunction.node_in`).

This module cuts the lines into chunks and groups and says what each reads of the
others; the pieces are assembly.py's, and functions.py writes and compiles the
functions' text.
"""

from __future__ import annotations

import re

from .assembly import LOCAL, Assembly, Block, Chunk, ChunkPlan, Group, Line

CHUNK = 200
"""Node lines per chunk function. A chunk call and its reads of earlier chunks cost
a little every cycle; a redefinition recompiles at least one chunk (bench/redefine.py)."""
ECHUNK = 400
"""Lines of elements' code per group function: a call and its parameters cost a little
every cycle, a redefined element's group is compiled again (bench/redefine.py)."""

_LOAD = re.compile(r"s\d+ = __(?:st|in)\[\d+\]")


def assemble(a: Assembly, body: list[Line], value_exprs: list[str], single: bool) -> None:
    """Cut `body` into chunks and decide what each exports (a full generation); the
    elements' code (the tail's lines of a Block) into groups."""
    g = a.grouping
    blocks: dict[int, Block] = {}
    for line in a.tail:
        if line.block is not None:
            blocks.setdefault(id(line.block), line.block).lines.append(line)
    g.blocks = list(blocks.values())
    a.tail = [line for line in a.tail if line.block is None]
    size = len(body) + sum(len(b.lines) for b in g.blocks)
    _chunk(a.chunking, body, chunked=not single and size > CHUNK)
    if not a.chunking.chunked:
        a.values = [(-1, i) for i in range(len(value_exprs))]
        a.tail_values = list(value_exprs)
        return
    _exports(a, value_exprs)


def _chunk(c: ChunkPlan, body: list[Line], chunked: bool) -> None:
    """`body` cut into chunks (one if not `chunked`), and where each node and local is."""
    c.chunked = chunked
    c.loads, c.tail_loads = {}, []
    if chunked:  # a load is read again where it is read: cheaper than returned by a chunk
        c.loads = {
            x.local: x
            for x in body
            if x.local is not None and x.indent == 1 and _LOAD.fullmatch(x.code)
        }
        body = [x for x in body if x.local not in c.loads]
    c.chunks = [Chunk(part, []) for part in _cut(body)] if chunked else [Chunk(body, [])]
    c.where = {id(x.node): -1 for x in c.loads.values()}
    c.home = {}
    for k, chunk in enumerate(c.chunks):
        for line in chunk.lines:
            if line.node is not None:
                c.where[id(line.node)] = k
            if line.local:
                c.home[line.local] = k


def _exports(a: Assembly, value_exprs: list[str]) -> None:
    """The elements' groups; where each value comes from (a chunk, a group or the step
    function itself), what each chunk and group imports, and so what each chunk
    exports."""
    c = a.chunking
    exported: list[dict[str, int]] = [{} for _ in c.chunks]

    def export(local: str) -> tuple[int, int]:
        k = c.home[local]
        pos = exported[k].setdefault(local, len(exported[k]))
        return k, pos

    homes = _groups(a)
    a.values, a.tail_values = [], []
    for e in value_exprs:  # the named signals first, in order
        if e in c.home:
            a.values.append(export(e))
        elif e in homes:
            g = a.grouping.groups[homes[e]]
            a.values.append((-2 - homes[e], len(g.exports)))
            g.exports.append(e)
        else:
            a.values.append((-1, len(a.tail_values)))
            a.tail_values.append(e)
    for k, chunk in enumerate(c.chunks):
        chunk.loads = _loads_of(c, chunk.lines)
        for line in chunk.lines:
            for x in line.read():
                j = c.home.get(x)
                if j is not None and j != k and x not in chunk.imports:
                    chunk.imports[x] = export(x)
    for g in a.grouping.groups:
        for line in g.lines():
            for x in line.read():
                if x in c.home and x not in g.imports:
                    g.imports[x] = export(x)
    c.tail_imports = _tail_imports(a, export)
    for k, chunk in enumerate(c.chunks):
        chunk.exports = list(exported[k])


_ALIAS = re.compile(r"(__v\d+) = (s\d+)")


def _groups(a: Assembly) -> dict[str, int]:
    """The elements' blocks cut into groups; each load goes to the first group reading
    it, with the aliases of it: what each group computes of the values, by local."""
    a.grouping.groups = [Group(part) for part in _cut_blocks(a.grouping.blocks)]
    a.grouping.group_of = {}
    owner: dict[str, int] = {}
    for k, g in enumerate(a.grouping.groups):
        a.grouping.group_of.update((b.key, k) for b in g.blocks)
        for line in g.lines():
            for x in line.read():
                if x in a.chunking.loads:
                    owner.setdefault(x, k)
    for x, k in owner.items():
        a.grouping.groups[k].own.append(a.chunking.loads[x])
    a.grouping.load_owner = owner
    tail: list[Line] = []
    homes = dict(owner)
    for line in a.tail:
        m = None if line.raw else _ALIAS.fullmatch(line.code)
        home = owner.get(m.group(2)) if m else None
        if m is None or home is None:
            tail.append(line)
        else:
            a.grouping.groups[home].aliases.append(line)
            homes[m.group(1)] = home
    a.tail = tail
    return homes


def _cut(body: list[Line]) -> list[list[Line]]:
    parts, start = [], 0
    for i, line in enumerate(body):
        if i - start >= CHUNK and line.splits():
            parts.append(body[start:i])
            start = i
    parts.append(body[start:])
    return parts


def _cut_blocks(blocks: list[Block]) -> list[list[Block]]:
    """Consecutive blocks, ECHUNK lines or more a group (a block is never cut)."""
    parts: list[list[Block]] = [[]]
    size = 0
    for b in blocks:
        if size >= ECHUNK:
            parts.append([])
            size = 0
        parts[-1].append(b)
        size += len(b.lines)
    return parts if blocks else []


def _tail_imports(a: Assembly, export) -> dict[str, tuple[int, int]]:
    imports: dict[str, tuple[int, int]] = {}
    read: set[str] = set()
    for text in [*(line.code for line in a.tail), *a.tail_values, a.nx]:
        for x in LOCAL.findall(text):
            read.add(x)
            if x in a.chunking.home and x not in imports:
                imports[x] = export(x)
    # every load in the step function itself but those a group reads first (a named one
    # is a value anyway): there its line says what it is; a chunk's copy does not (`grl
    # show`: one line per signal)
    owned = {line.local for g in a.grouping.groups for line in g.own}
    a.chunking.tail_loads = [
        x for x in a.chunking.loads.values() if x.local not in owned or x.local in read
    ]
    return imports


def _loads_of(chunking: ChunkPlan, lines: list[Line]) -> list[Line]:
    """The load lines `lines` read (each once, in the order first read)."""
    loads = chunking.loads
    if not loads:
        return []
    out: dict[str, Line] = {}
    for line in lines:
        for x in line.read():
            if x in loads:
                out.setdefault(x, loads[x])
    return list(out.values())


def own_chunk(chunking: ChunkPlan, k: int, dirty: set[int]) -> None:
    """Chunk `k` of a plan copied from a previous one (a redefinition's), copied in
    turn before its first change; `dirty`: the chunks already its own."""
    if k in dirty:
        return
    old = chunking.chunks[k]
    c = type(old)(list(old.lines), list(old.exports))
    c.imports = dict(old.imports)
    c.loads = old.loads
    chunking.chunks[k] = c
    dirty.add(k)


def reimport(a: Assembly, dirty: set[int], own) -> bool:
    """After the lines of the `dirty` chunks changed: their imports anew, and what the
    chunks they read export (appended, so nothing else moves). False if a local some
    other chunk reads is gone (then the caller generates everything anew). `own(j)`
    makes chunk j the caller's to change (copied from the previous assembly)."""
    if not a.chunking.chunked:
        return True
    for k in sorted(dirty):
        c = a.chunking.chunks[k]
        defined = {line.local for line in c.lines if line.local}
        for i, x in enumerate(c.exports):
            if x is not None and x not in defined:
                c.exports[i] = None  # gone: its place stays, so no other index moves
        c.imports = {}
        c.loads = _loads_of(a.chunking, c.lines)
        for line in c.lines:
            for x in line.read():
                j = a.chunking.home.get(x)
                if j is None or j == k or x in c.imports:
                    continue
                if j > k:
                    return False
                if x not in a.chunking.chunks[j].exports:
                    own(j)  # its text changes: one more local returned
                    a.chunking.chunks[j].exports.append(x)
                c.imports[x] = (j, a.chunking.chunks[j].exports.index(x))
    for part in [
        *a.chunking.chunks,
        *a.grouping.groups,
        None,
    ]:  # every read still finds what it reads
        imports = a.chunking.tail_imports if part is None else part.imports
        for x, (j, i) in imports.items():
            if a.chunking.chunks[j].exports[i] != x:
                return False
    return True
