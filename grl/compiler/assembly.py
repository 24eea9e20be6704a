"""The pieces of an assembly (assemble.py): the generated lines (`Line`), the chunk
functions they are cut into (`Chunk`, the `ChunkPlan`), the elements' code (`Block`)
and the group functions it is cut into (`Group`, the `GroupPlan`), and the `Assembly`
that holds them with the state layout, what a later redefinition rebuilds from."""

from __future__ import annotations

import re
import types

from .layout import StateLayout

LOCAL = re.compile(r"\bs\d+\b")
"""A local of the generated code (`s12`: node 12's value)."""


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
        self.local = head if LOCAL.fullmatch(head) else None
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
            found = LOCAL.findall(self.code)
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
