"""A large program's step function cut into parts: C compilers optimize one function in
a time that grows faster than its length (gcc -O1: 2 s for 20,000 lines in parts, 25 s
as one function), so past `LINES` lines the step's statements go into functions of at
most `PART` lines each, called in order, and the values they share move from locals into
one struct (`NAME_locals`, on the stack of the step function). A smaller program keeps
one function, whose locals read as the Python step function's do."""

from __future__ import annotations

import re

from . import shapes

LINES = 2000
"""A step function longer than this is cut into parts."""
PART = 400
"""The most lines of one part (an element's code is never cut)."""

_DECL = re.compile(
    r"^(?P<pad>\s*)(?P<const>const )?(?P<type>bool|int64_t|grl_real) (?P<star>\*?)"
    r"(?P<name>s\d+)(?P<dims>\[\d+\])?(?: = (?P<value>.*?))?;(?P<rest>.*)$"
)
_LOCAL = re.compile(r"(?<![\w.>])s(\d+)\b")  # not a field: out->s3, nx.s3
_DEFERRED = re.compile(r"(?<![\w.>])(w_set_\w+|w_\w+)\b")


def split(
    p: str,
    units: list[list[str]],
    head: list[str],
    tail: list[str],
    end: list[str],
    structs: dict[str, shapes.Types] | None = None,
) -> tuple[list[str], list[str]]:
    """The parts' definitions (the locals struct first) and the step function's lines
    between its opening and `if (err) return err;`: `units` the statements in order
    (each a list kept in one part), `head` the element section's declarations (ps, now,
    the deferred writes), `tail` what runs after every part (the deferred writes
    applied), `end` what follows (the outputs written, the unused marks). With
    `structs` (the fields of "state" and "inputs"), runs of units of one shape share a
    function (shapes.py)."""
    fields: list[str] = []
    deferred = _deferred_fields(head, fields)
    moved = [
        [re.sub(r"\bnx\.", "nx->", _moved(line, fields, deferred, "v->")) for line in unit]
        for unit in units
    ]
    shared: list[str] = []
    if structs is not None:
        known = {**structs, "locals": shapes.fields_of(fields)}
        shared, moved = shapes.share(p, moved, known, head)
    parts: list[list[str]] = [[]]
    for unit in moved:
        if parts[-1] and len(parts[-1]) + len(unit) > PART:
            parts.append([])
        parts[-1] += unit
    defs = [f"typedef struct {p}_locals {{", *fields, "    char unused;", f"}} {p}_locals;", ""]
    defs += shared
    calls = []
    for k, lines in enumerate(parts):
        own = shapes.scratch_locals(lines, head)
        defs += [
            f"static void {p}_part{k}(const {p}_state *st, {p}_state *nx, "
            f"const {p}_inputs *in, {p}_locals *v,",
            "        grl_real time, grl_real dt, int64_t cycle, int *errp) {",
            "    int err = 0;",
            *own,
            "    (void)st; (void)nx; (void)in; (void)v; (void)time; (void)dt; (void)cycle;",
            *lines,
            "    if (err && !*errp) *errp = err;",
            "}",
            "",
        ]
        calls.append(f"    {p}_part{k}(st, nx, in, &v, time, dt, cycle, &err);")
    main = [
        f"    {p}_locals v;",
        "    memset(&v, 0, sizeof v);",
        *calls,
        *[_moved(line, [], deferred, "v.") for line in tail],
    ]
    return defs, [re.sub(r"\bnx\.", "nx->", x) for x in main] + [
        _moved(line, [], deferred, "v.") for line in end
    ]


def _deferred_fields(head: list[str], fields: list[str]) -> set[str]:
    """The deferred writes' variables, made fields (zero: not set)."""
    names = set()
    for line in head:
        for decl in line.strip().split("; "):
            m = re.fullmatch(r"(bool|int64_t|grl_real) (w_\w+)(\[\d+\])?(?: = \S+?)?;?", decl)
            if m:
                fields.append(f"    {m.group(1)} {m.group(2)}{m.group(3) or ''};")
                names.add(m.group(2))
    return names


def split_declaration(line: str) -> tuple[str, str] | None:
    """A local's declaration in two: what declares it, with no value (`grl_real s4`,
    `const grl_real *s3`, `bool s7[3]`), and the line that sets its value (an array's
    initializer element by element; its comment alone, or "", when it has no value). None
    for a line that declares no local."""
    m = _DECL.match(line)
    if m is None:
        return None
    const = (m["const"] or "") if m["star"] else ""  # a pointer to what it may not change
    declared = f"{const}{m['type']} {m['star']}{m['name']}{m['dims'] or ''}"
    pad, name, value, rest = m["pad"], m["name"], m["value"], m["rest"]
    if value is None:
        return declared, (f"{pad}/* {name} */{rest}" if rest.strip() else "")
    if value.startswith("{"):  # an array's initializer: element by element
        items = value.strip("{}").split(", ")
        return declared, pad + " ".join(f"{name}[{i}] = {x};" for i, x in enumerate(items)) + rest
    return declared, f"{pad}{name} = {value};{rest}"


def _moved(line: str, fields: list[str], deferred: set[str], to: str) -> str:
    """`line` with its locals read from the locals struct (`to` is `v->` or `v.`); a
    declaration becomes a field (added to `fields`) and an assignment."""
    split = split_declaration(line)
    if split is not None:
        fields.append(f"    {split[0]};")
        line = split[1]
    code, sep, note = line.partition("/*")  # a comment's words stay (a file s1.grl)
    code = _LOCAL.sub(lambda k: f"{to}s{k.group(1)}", code)
    code = _DEFERRED.sub(
        lambda k: f"{to}{k.group(1)}" if k.group(1) in deferred else k.group(1), code
    )
    return code + sep + note


def writes(p: str, lines: list[str]) -> tuple[list[str], list[str]]:
    """The outputs' writes in parts too (a native step function writes every named
    signal): their definitions, and the calls the step function makes."""
    defs, calls = [], []
    for k in range(0, len(lines), PART):
        defs += [
            f"static void {p}_outputs{k // PART}(const {p}_locals *v, {p}_outputs *out) {{",
            *[_LOCAL.sub(lambda m: f"v->s{m.group(1)}", x) for x in lines[k : k + PART]],
            "}",
            "",
        ]
        calls.append(f"    {p}_outputs{k // PART}(&v, out);")
    return defs, calls
