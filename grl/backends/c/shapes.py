"""Elements of one shape share one function (docs/c-backend.md, "Many plans of one
shape"): in a large program, a run of consecutive units (a plan's or an action's code)
that differ only in the fields they use and in their constants becomes one function and
a constant table with a row per unit, called once for each row, in the units' order. Its
C is the size of one unit, not of the run: 1,000 plans made by one macro are 1,000 copies
of the same code, a cycle that runs every copy is bound by fetching its instructions,
and a board has no flash for them. Each row's pointers reach the fields its unit used
and its constants are its unit's, so each line does what it did.

A unit whose code cannot be read this way (`sizeof`, an address taken, a nested field,
a string) stays as it is."""

from __future__ import annotations

import re
from dataclasses import dataclass

MIN_RUN = 3
"""Fewer consecutive units of one shape than this stay as they are."""
MIN_LINES = 3
"""A unit shorter than this (a signal's line) stays as it is: it reads as grl show's."""

_TOKEN = re.compile(r"\b(st|nx|in|v)->(\w+)")
_NUMBER = re.compile(r"INT64_C\(-?\d+\)|(?<![\w.])\d+(?:\.\d*)?(?:e[-+]?\d+)?f?(?![\w.(])")
_CASE = re.compile(r"\bcase\s+\(?-?\d+\)?\s*:")
_FIELD = re.compile(
    r"^\s+(?P<type>(?:const )?(?:bool|int64_t|grl_real)(?: \*)?) ?(?P<name>\w+)"
    r"(?:\[(?P<n>\d+)\])?;"
)
_BASES = {"st": "state", "nx": "state", "in": "inputs", "v": "locals"}

Types = dict[str, tuple[str, int]]
"""A struct's fields: name -> (C type, elements: 0 for a scalar)."""


def fields_of(lines: list[str]) -> Types:
    """The fields of a struct from its declaration lines (`    grl_real s4;`)."""
    found: Types = {}
    for line in lines:
        m = _FIELD.match(line)
        if m:
            found[m["name"]] = (m["type"].rstrip(), int(m["n"] or 0))
    return found


@dataclass
class _Unit:
    """A unit read as a shape: its lines with a hole at each field reference and each
    number (`\\0j\\0`), what filled each hole, and the comment naming it."""

    shape: tuple[str, ...]  # the lines without comments, each hole its kind: the key
    holes: list[tuple[str, str]]  # ("st", "p0_state"), ("int", "1001")
    lines: list[str]
    label: str


def _literal_type(text: str) -> str:
    """The C type of a column holding a number as written: its own type (a real's
    `double` or `float`; `int` for an integer that is an int on every C99 target), or
    int64_t for an integer an `int` may not hold (16 bits on an 8-bit board)."""
    if re.search(r"[.e]", text) and not text.startswith("INT64_C"):
        return "float" if text.endswith("f") else "double"
    if text.startswith("INT64_C") or abs(int(text)) > 32767:
        return "int64_t"
    return "int"


def _signed(code: str, start: int, floor: int) -> int:
    """Where a number starts with its sign: a negative constant (`x > -1.5`) is the same
    hole as a positive one, a subtraction (`x - 1.5`) is not."""
    if start - 1 < floor or code[start - 1] != "-":
        return start
    before = code[: start - 1].rstrip()
    return start - 1 if not before or before[-1] in "(,=<>!?:+-*/%&|[" else start


def _read(unit: list[str], structs: dict[str, Types]) -> _Unit | None:
    holes: list[tuple[str, str]] = []
    shape: list[str] = []
    lines: list[str] = []
    label = ""
    for line in unit:
        code, sep, comment = line.partition("/*")
        if sep and not label:
            label = "/*" + comment
        if "sizeof" in code or '"' in code or "'" in code:
            return None
        cases = [m.span() for m in _CASE.finditer(code)]
        found = sorted([*_TOKEN.finditer(code), *_NUMBER.finditer(code)], key=lambda m: m.start())
        cut, key, at = [], [], 0
        for m in found:
            if m.start() < at or any(a <= m.start() < b for a, b in cases):
                continue  # a case label's number: the switch's constant
            if m.re is _TOKEN:
                base, name = m.group(1), m.group(2)
                field = structs[_BASES[base]].get(name)
                if field is None or code[: m.start()].rstrip().endswith("&"):
                    return None
                if code[m.end() : m.end() + 1] == ".":
                    return None
                hole, kind = (base, name), f"{base} {field}"
                start = m.start()
            else:
                start = _signed(code, m.start(), at)
                hole = (_literal_type(m.group(0)), code[start : m.end()])
                kind = hole[0]
            cut += [code[at:start], f"\0{len(holes)}\0"]
            key += [code[at:start], f"\0{kind}\0"]
            holes.append(hole)
            at = m.end()
        cut.append(code[at:])
        key.append(code[at:].rstrip())
        lines.append("".join(cut) + sep + comment)
        shape.append("".join(key))
    return _Unit(tuple(shape), holes, lines, label.strip())


def scratch_locals(lines: list[str], head: list[str]) -> list[str]:
    """The declarations a function made of element code needs for what `lines` use:
    the plan state being run (`ps`), the time in ms (`now`, from `head`)."""
    text = "\n".join(lines)
    own = []
    if re.search(r"\bps\b", text):
        own.append("    int ps = 0;  /* the plan state being run */")
    if re.search(r"\bnow\b", text):
        own += [line for line in head if "grl_real now" in line]
    return own


def share(
    p: str, units: list[list[str]], structs: dict[str, Types], head: list[str]
) -> tuple[list[str], list[list[str]]]:
    """The definitions of the shared functions and tables, and `units` with each run of
    one shape replaced by its loop. `structs` holds the fields of "state", "inputs" and
    "locals"; `head` the element section's declarations (`now`)."""
    read = [_read(u, structs) if len(u) >= MIN_LINES else None for u in units]
    defs: list[str] = []
    out: list[list[str]] = []
    shared = 0  # the functions made so far: the next one's number
    k = 0
    while k < len(units):
        first = read[k]
        end = k + 1
        while first is not None and end < len(units):
            nxt = read[end]
            if nxt is None or nxt.shape != first.shape:
                break
            end += 1
        if first is None or end - k < MIN_RUN:
            out.append(units[k])
            k += 1
            continue
        run = [u for u in read[k:end] if u is not None]
        more, loop = _shared(p, shared, run, structs, head)
        shared += 1
        defs += more
        out.append(loop)
        k = end
    return defs, out


def _shared(
    p: str, n: int, run: list[_Unit], structs: dict[str, Types], head: list[str]
) -> tuple[list[str], list[str]]:
    name = f"{p}_shape{n}"
    first = run[0]
    columns: dict[tuple[tuple[str, str], ...], int] = {}  # a hole's values → its column
    holes: list[int] = []  # each column's first hole
    fill: list[str] = []  # what each hole of the first unit's lines becomes
    members: list[str] = []  # the row struct's members
    pointers: dict[str, str] = {}  # the function's pointers to its row's fields
    for j, hole in enumerate(first.holes):
        values = tuple(u.holes[j] for u in run)
        if all(v == hole for v in values):
            fill.append(f"{hole[0]}->{hole[1]}" if hole[0] in _BASES else hole[1])
            continue
        base = hole[0] if hole[0] in _BASES else ""
        # a field's offset is one column however it is reached (st->f and nx->f)
        key = tuple((_BASES[b], f) for b, f in values) if base else values
        c = columns.get(key)
        if c is None:
            c = columns[key] = len(columns)
            holes.append(j)
            members.append(f"    unsigned o{c};" if base else f"    {hole[0]} c{c};")
        if not base:
            fill.append(f"r->c{c}")
            continue
        ctype, elements = structs[_BASES[base]][hole[1]]
        pointer = f"{base}_{c}"
        if pointer not in pointers:
            const = "const " if base in ("st", "in") else ""
            at = f"({const}char *){base} + r->o{c}"
            pointers[pointer] = f"    {ctype} {const}*{pointer} = ({ctype} {const}*)({at});"
        fill.append(pointer if elements else f"(*{pointer})")
    rows = []
    for u in run:
        cells = []
        for j in holes:
            hole = u.holes[j]
            if hole[0] in _BASES:
                cells.append(f"offsetof({p}_{_BASES[hole[0]]}, {hole[1]})")
            else:
                cells.append(hole[1])
        rows.append("    {" + ", ".join(cells) + "},  " + u.label)
    body = [re.sub(r"\0(\d+)\0", lambda m: fill[int(m.group(1))], line) for line in first.lines]
    own = scratch_locals(body, head)
    labels = f"{run[0].label.strip('/* ')} ... {run[-1].label.strip('/* ')}"
    defs = [
        f"/* {len(run)} elements of one shape ({labels}): one function, called for each",
        "   row of its table; its lines name the first of them, each row its own. */",
        f"typedef struct {name}_row {{",
        *members,
        f"}} {name}_row;",
        f"static const {name}_row {name}_rows[{len(run)}] = {{",
        *rows,
        "};",
        f"static void {name}(const {p}_state *st, {p}_state *nx, const {p}_inputs *in,",
        f"        {p}_locals *v, grl_real time, grl_real dt, int64_t cycle, int *errp,",
        f"        const {name}_row *r) {{",
        "    int err = 0;",
        *own,
        *pointers.values(),
        "    (void)st; (void)nx; (void)in; (void)v; (void)time; (void)dt; (void)cycle;",
        *body,
        "    if (err && !*errp) *errp = err;",
        "}",
        "",
    ]
    loop = [
        f"    /* {labels}: {name} for each row */",
        f"    for (int row = 0; row < {len(run)}; row++)",
        f"        {name}(st, nx, in, v, time, dt, cycle, &err, &{name}_rows[row]);",
    ]
    return defs, loop
