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
"""

from __future__ import annotations

import builtins
import itertools
import linecache
import re
import types
import warnings

from grl.source import register_source, text_lines

from .layout import StateLayout

CHUNK = 200
"""Node lines per chunk function. A chunk call and its reads of earlier chunks cost
a little every cycle; a redefinition recompiles at least one chunk (bench/redefine.py)."""
ECHUNK = 400
"""Lines of elements' code per group function: a call and its parameters cost a little
every cycle, a redefined element's group is compiled again (bench/redefine.py)."""

HEAD = "__in, __st, __t, __dt, __cycle"
_LOCAL = re.compile(r"\bs\d+\b")
_LOAD = re.compile(r"s\d+ = __(?:st|in)\[\d+\]")
_codes = itertools.count(1)


class Line:
    """One generated line: its code, the node it computes (for errors) and the label
    of its comment (for `lines_of`); `raw` lines (an element's code) are kept as given."""

    __slots__ = ("code", "node", "label", "raw", "local", "reads", "span", "indent", "block")

    def __init__(
        self,
        code: str,
        node,
        label: str | None,
        raw: bool = False,
        span: object = None,
        indent: int = 1,
    ) -> None:
        self.code = code
        self.indent = indent  # statement depth in the function (an if's arm: 2, ...)
        self.node = node
        self.label = label
        self.raw = raw
        self.span = span if span is not None else getattr(node, "span", None)
        head = code.split(" = ", 1)[0] if not raw else ""
        self.local = head if _LOCAL.fullmatch(head) else None
        self.reads: list[str] | None = None  # locals read, found when chunking needs it
        self.block: Block | None = None  # the element whose code it is, if any

    def text(self) -> str:
        if self.raw:
            return self.code
        span = f"  {self.span}" if self.span else ""
        return f"{'    ' * self.indent}{self.code}  # {self.label}{span}"

    def splits(self) -> bool:
        """Whether a chunk may start at this line (not inside an if statement's arms)."""
        if self.raw:
            return len(self.code) > 4 and self.code[:4] == "    " and self.code[4] != " "
        return self.indent == 1 and not self.code.startswith(("else", "elif"))

    def read(self) -> list[str]:
        if self.reads is None:
            found = _LOCAL.findall(self.code)
            self.reads = [x for x in found if x != self.local] if self.local else found
        return self.reads


class Chunk:
    """Consecutive node lines compiled as one function."""

    __slots__ = ("lines", "exports", "imports", "loads", "text", "nlines", "map", "reads")

    def __init__(self, lines: list[Line], exports: list[str | None]) -> None:
        self.lines = lines
        self.exports = exports  # locals returned, in a fixed order (None: gone)
        self.imports: dict[str, tuple[int, int]] = {}  # local → (chunk, index)
        self.loads: list[Line] = []  # the loads (`__st[j]`, `__in[i]`) it reads, its own
        self.text = ""
        self.nlines: list[str] = []  # the text's lines, as linecache holds them
        self.map: list = []  # the Line of each line of the text (None: no node)
        self.reads = ""  # the chunks it reads, as parameters


class Block:
    """The code of one state-machine element (an action, a plan): its lines, and the
    per-cycle values it reads that the generator defines (`__now`, `__w`)."""

    __slots__ = ("key", "lines", "uses")

    def __init__(self, key: tuple, uses: set[str]) -> None:
        self.key = key  # (the family's index, the element's name)
        self.lines: list[Line] = []
        self.uses = uses


class Group:
    """Consecutive elements' code compiled as one function, called by the step function
    after every signal: the loads it is the first to read (`own`, its lines; the step
    function does not read them) and the aliases of those it returns with them as
    values (`exports`, fixed when the group is made: a redefinition changes this
    function's text only); what it reads of the chunks (`imports`) and any other load
    (read again)."""

    __slots__ = ("blocks", "own", "aliases", "exports", "imports", "reads", "text", "nlines", "map")

    def __init__(self, blocks: list[Block]) -> None:
        self.blocks = blocks
        self.own: list[Line] = []
        self.aliases: list[Line] = []
        self.exports: list[str] = []
        self.imports: dict[str, tuple[int, int]] = {}  # local → (chunk, index)
        self.reads = ""
        self.text = ""
        self.nlines: list[str] = []
        self.map: list = []

    def lines(self) -> list[Line]:
        return [line for b in self.blocks for line in b.lines]


class ChunkPlan:
    """The node lines cut into chunk functions: the chunks (one when the program is
    short: `chunked` False), where each node's line and each local is (`where`, `home`:
    the chunk, -1 for a load, which is read again where it is read), the loads, and
    what the step function itself reads of the chunks and of the loads."""

    __slots__ = ("chunked", "chunks", "loads", "where", "home", "tail_imports", "tail_loads")

    def __init__(self) -> None:
        self.chunked = False
        self.chunks: list[Chunk] = []
        self.loads: dict[str, Line] = {}  # local → its load line, copied where read
        self.where: dict[int, int] = {}  # id(node) → its chunk
        self.home: dict[str, int] = {}  # local → its chunk
        self.tail_imports: dict[str, tuple[int, int]] = {}
        self.tail_loads: list[Line] = []  # the loads the step function itself reads

    def copy(self) -> ChunkPlan:
        """For a redefinition: the list of chunks and the maps it changes its own (a
        chunk itself is copied before its first change, `own_chunk`); the loads and
        what the step function reads shared until it replaces them."""
        out = ChunkPlan()
        out.chunked = self.chunked
        out.chunks = list(self.chunks)
        out.loads = self.loads
        out.where = dict(self.where)
        out.home = dict(self.home)
        out.tail_imports = self.tail_imports
        out.tail_loads = self.tail_loads
        return out


class GroupPlan:
    """The elements' code: one Block per element in the order it runs, cut into group
    functions (`groups`; `group_of`, a block's key → its group), the group that first
    reads each load (`load_owner`), and what the blocks ask the generator for (`uses`:
    `__now`, `__w`), found once."""

    __slots__ = ("blocks", "groups", "group_of", "load_owner", "uses")

    def __init__(self) -> None:
        self.blocks: list[Block] = []
        self.groups: list[Group] = []
        self.group_of: dict[tuple, int] = {}
        self.load_owner: dict[str, int] = {}  # a load's local → the group reading it first
        self.uses: set[str] | None = None

    def copy(self) -> GroupPlan:
        """For a redefinition: the list of groups its own (a group itself is copied
        before its first change, regroup.py); the rest shared until it replaces them
        (the same elements in the same groups)."""
        out = GroupPlan()
        out.blocks = self.blocks
        out.groups = list(self.groups)
        out.group_of = self.group_of
        out.load_owner = self.load_owner
        out.uses = self.uses  # (elements.py keeps it the same)
        return out


class Assembly:
    """Everything a later redefinition needs to rebuild only what changed: the state
    layout (`layout`), the chunk plan (`chunking`), the group plan (`grouping`); the
    tail (next state, aliases) and the values the step function returns; the code of
    each node and the namespace the functions run in; the compiled functions."""

    def __init__(self, layout: StateLayout) -> None:
        self.layout = layout
        self.chunking = ChunkPlan()
        self.grouping = GroupPlan()
        self.tail: list[Line] = []
        self.tail_values: list[str] = []  # the tail's own values (aliases, constants)
        self.nx = "[]"
        self.main: tuple | None = None  # the step function's text, kept while it is the same
        self.roots_offsets: list[int] = []
        self.root_ids: frozenset[int] | None = None  # the cells' nodes, once asked for
        self.values: list[tuple[int, int]] = []  # value index → (chunk or -1, position)
        self.roots_template: dict = {}  # roots over `values` indices
        self.compiled: dict[str, types.CodeType] = {}  # a function's text → its code
        self.ns: dict = {}
        self.code: dict[int, str] = {}  # id(node) → the expression or local its readers write

    def copy(self) -> Assembly:
        """The assembly a redefinition rebuilds from this one: the chunk and group
        plans copied (`ChunkPlan.copy`, `GroupPlan.copy`) and the namespace (it binds
        new functions); the rest shared until the redefinition replaces it (the state
        layout; the code of each node, only added to: a node's code never changes but
        the root's)."""
        a = Assembly(self.layout)
        a.chunking = self.chunking.copy()
        a.grouping = self.grouping.copy()
        a.tail = self.tail
        a.tail_values = self.tail_values
        a.nx = self.nx
        a.main = self.main
        a.roots_offsets = self.roots_offsets
        a.root_ids = self.root_ids  # (the same cells: a new definition's _add forgets them)
        a.values = self.values
        a.roots_template = self.roots_template
        a.compiled = self.compiled
        a.ns = dict(self.ns)
        a.code = self.code
        return a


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


def group_uses(g: Group) -> set[str]:
    return set().union(*(b.uses for b in g.blocks))


def _tail_imports(a: Assembly, export) -> dict[str, tuple[int, int]]:
    imports: dict[str, tuple[int, int]] = {}
    read: set[str] = set()
    for text in [*(line.code for line in a.tail), *a.tail_values, a.nx]:
        for x in _LOCAL.findall(text):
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
    prefix = "\n".join(main) + "\n"
    # the loads and the tail (the aliases and next state: most of the step function
    # of a program with many plans) are the same lists on the incremental path: their
    # text is made once, the function's if the rest is the same too
    kept = a.main
    if kept is None or kept[0] is not a.tail or kept[1] is not a.chunking.tail_loads:
        rest = "".join(f"{line.text()}\n" for line in [*a.chunking.tail_loads, *a.tail])
        kept = (a.tail, a.chunking.tail_loads, rest, None, None)
    if kept[3] != prefix + ret:
        text = prefix + kept[2] + ret
        tail_map = [None] * (len(calls) + 1)
        made = (text, text_lines(text), known + a.tail + tail_map)
        kept = (*kept[:3], prefix + ret, made)
    a.main = kept
    parts.append(kept[4])
    parts += [(c.text, c.nlines, c.map) for c in a.chunking.chunks]
    parts += [(g.text, g.nlines, g.map) for g in a.grouping.groups]
    names = ["__grl_step", *(f"__c{k}" for k in range(len(a.chunking.chunks)))]
    names += [f"__e{k}" for k in range(len(a.grouping.groups))]
    return parts, names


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
