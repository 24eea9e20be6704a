"""A linked program as portable C99 (docs/c-backend.md): a header with the `NAME_state`,
`NAME_inputs` and `NAME_outputs` structs and the functions, and a source file with
`NAME_init`, `NAME_step` and `NAME_error`, no dynamic memory and no globals but
constant tables. Each line names its signal and place, as `grl show` does for Python."""

from __future__ import annotations

import math
import re
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field

from grl.compiler import parts
from grl.compiler.network import GroupNode, Network, Node, flatten
from grl.compiler.step import StepFunction
from grl.signals.machine import Code, Emission

from . import large, shapes
from .elements import Translator, Widen
from .nodes import Nodes
from .prelude import prelude
from .types import CType, Refused, comment, identifier, infer, of_value, unique


@dataclass
class Field:
    """A field of one of the structs: its C name, type, the GRL name and place."""

    name: str
    ctype: CType
    label: str
    where: str = ""
    none_is_nan: bool = False  # a true-time's start: Python's None is NaN


@dataclass
class Output:
    """A named signal in the outputs struct: a field, or a group of them."""

    name: str
    cname: str
    node: Node | None = None
    ctype: CType | None = None
    fields: list[Output] = field(default_factory=list)
    group: str = ""


@dataclass
class CProgram:
    """The generated C of one program, and what a caller needs to drive it."""

    name: str  # the C prefix: wall_follow
    header: str
    source: str
    inputs: list[Field]
    state: list[Field]  # one per state slot, in slot order
    outputs: list[Output]
    errors: list[str]
    single: bool

    @property
    def files(self) -> dict[str, str]:
        return {f"{self.name}.h": self.header, f"{self.name}.c": self.source}


def compile_program(
    step: StepFunction,
    name: str,
    single: bool = False,
    every_signal: bool = False,
    source: str = "",
    initial: Sequence[object] | None = None,
    share: bool = True,
) -> CProgram:
    """The C of `step`'s program, its functions prefixed `name`; `every_signal`: the
    outputs struct holds every named signal (the native step function's), not only the
    outputs; `initial`: the state before cycle 0 (`Runtime.committed_state`, which holds
    the top level's (start ...)), else each slot's initial value; `share`: elements of
    one shape share a function (shapes.py). Raises Refused (a LinkError) for what C
    cannot be."""
    reals: set[int] = set()  # registers written reals though they start as integers
    while True:
        gen = _Generator(
            step, identifier(name), single, every_signal, reals, source, initial, share
        )
        try:
            return gen.program()
        except Widen as w:
            j = next(j for j, f in enumerate(gen.state) if f.name == w.field)
            reals.add(next(nid for nid, k in gen.state_slot.items() if k == j))


class _Generator:
    def __init__(
        self,
        step: StepFunction,
        name: str,
        single: bool,
        every: bool,
        reals: set[int],
        source: str,
        initial: Sequence[object] | None,
        share: bool = True,
    ) -> None:
        self.step, self.net, self.name, self.single = step, step.network, name, single
        self.share = share  # elements of one shape share a function (shapes.py)
        net = self.net
        self.cells = {n: x for n, x in net.cells.items() if every or net.roles.get(n) == "output"}
        visible = {id(x) for cell in self.cells.values() for x in flatten([cell])}
        self.types = infer(net, visible, reals)
        self.errors: list[str] = []
        self._error_codes: dict[str, int] = {}  # an error's text → its number
        layout = step.assembly.layout if step.assembly is not None else None
        self.state_slot = dict(layout.state_slot) if layout is not None else {}
        self.state = self._state_fields()
        self.inputs = [
            Field(f, self.types[id(n)], n.label, str(n.span or ""))
            for f, n in zip(unique([identifier(n.label) for n in net.inputs]), net.inputs)
        ]
        input_field = {id(n): f.name for n, f in zip(net.inputs, self.inputs)}
        self.nodes = Nodes(
            self.types, single, self._fail, self._state_field, lambda n: input_field[id(n)]
        )
        self.source_name = source or "a GRL program"
        self.initial = list(initial) if initial is not None else [s.init for s in step.slots]

    # --- the structs ----------------------------------------------------------------

    def _state_fields(self) -> list[Field]:
        slots = self.step.slots
        owner: dict[int, Node] = {}
        by_id = {id(n): n for n in self.net.nodes}
        for nid, j in self.state_slot.items():
            if nid in by_id:
                owner[j] = by_id[nid]
        names = unique([identifier(_slot_name(s.label)) for s in slots])
        out = []
        for j, s in enumerate(slots):
            node = owner.get(j)
            if node is None:  # the second slot of an integrator or a toggle
                prev = owner.get(j - 1)
                assert prev is not None, s.label
                t = CType("real" if prev.op == "integrator" else "bool")
                out.append(Field(names[j], t, s.label))
                continue
            t = self.types[id(node)]
            if node.op == "rising-edge" or node.op == "falling-edge":
                t = CType("bool", t.shape)
            out.append(Field(names[j], t, s.label, str(node.span or ""), node.op == "true-time"))
        return out

    def _state_field(self, n: Node, sub: int) -> str:
        return self.state[self.state_slot[id(n)] + sub].name

    def _fail(self, n: Node, message: str) -> int:
        where = f"{n.span}: " if n.span else ""
        text = f"{where}{message} (in {n.label})"
        if text not in self._error_codes:  # one number an error, however often it is asked
            self.errors.append(text)
            self._error_codes[text] = len(self.errors)
        return self._error_codes[text]

    def _outputs(self) -> list[Output]:
        names = unique([identifier(n) for n in self.cells])
        return [self._output(n, c, x) for (n, x), c in zip(self.cells.items(), names)]

    def _output(self, name: str, cname: str, x: Node | GroupNode) -> Output:
        if isinstance(x, GroupNode):
            fields = unique([identifier(f) for f in x.gtype.fields])
            return Output(
                name,
                cname,
                fields=[
                    self._output(f"{name}.{f}", c, p)
                    for f, c, p in zip(x.gtype.fields, fields, x.parts)
                ],
                group=x.gtype.name,
            )
        return Output(name, cname, x, self.types[id(x)])

    # --- the program ----------------------------------------------------------------

    def program(self) -> CProgram:
        net = self.net
        placed: dict[int, object] = {}
        arms: dict[int, tuple[parts.Arm, parts.Arm]] = {}
        if net.machines or parts.has_arms(net):
            placed, arms = parts.place(net)
        local: dict[object, list[Node]] = {}
        body: list[list[str]] = []  # the statements, each a unit of lines kept together
        inner: dict[parts.Arm, list[list[str]]] = {}  # an arm's, until its `if` is written
        for n in net.nodes:
            where = placed.get(id(n), parts.EVERY)
            if where is parts.UNREAD and n.kind == "state":
                where = parts.EVERY
            # what only one arm of an `if` reads is computed in that arm, as in Python: a
            # guard, (if (< i 3) (vector-ref v i) 0.0), keeps its arm from failing
            arm = where if isinstance(where, parts.Arm) and n.kind != "state" else None
            if where is parts.EVERY or arm is not None or n.kind == "state":
                lines = self._located(n, self.nodes.lines(n))
                if id(n) in arms:
                    lines = self._arms(n, arms[id(n)], inner) + lines
                if lines:
                    (inner.setdefault(arm, []) if arm is not None else body).append(lines)
            else:
                local.setdefault(where, []).append(n)
        assert not any(inner.values()), "lines placed in an arm no `if` holds"
        updates = [x for n in net.nodes if n.kind == "state" for x in self.nodes.next_state(n)]
        elements = self._elements(local) if net.machines else ([], [], [])
        outputs = self._outputs()
        return CProgram(
            self.name,
            self._header(outputs),
            self._source(body, updates, elements, outputs),
            self.inputs,
            self.state,
            outputs,
            self.errors,
            self.single,
        )

    def _arms(self, n: Node, pair: tuple[parts.Arm, parts.Arm], inner: dict) -> list[str]:
        """The `if` statement computing each arm's own lines of mux `n` (its value's line
        follows, choosing between them). Their locals are declared before it, zero, so that
        whatever follows reads them (C scopes a local to its block)."""
        branches = [[x for unit in inner.pop(arm, []) for x in unit] for arm in pair]
        if not any(branches):
            return []
        decls: list[str] = []
        stmts = [[s for line in b for s in _hoisted(line, decls)] for b in branches]
        test = self.nodes.truth(n.args[0])
        out = [*decls, f"    if ({test}) {{", *["    " + x for x in stmts[0]]]
        if stmts[1]:
            out += ["    } else {", *["    " + x for x in stmts[1]]]
        return out + ["    }"]

    def _local_lines(self, n: Node) -> list[str]:
        """The lines of a signal only a plan state reads, placed there, with its comment."""
        return [x[4:] for x in self._located(n, self.nodes.lines(n))]

    def _located(self, n: Node, lines: list[str]) -> list[str]:
        if not lines:
            return []
        where = f"  {n.span}" if n.span else ""
        lines = list(lines)
        lines[-1] += f"  /* {comment(f'{n.label}{where}')} */"
        return ["    " + x for x in lines]

    def _elements(
        self, local: dict[object, list[Node]]
    ) -> tuple[list[str], list[list[str]], list[str]]:
        """The element section: its declarations, each element's block, the deferred
        writes applied."""
        net, nodes = self.net, self.nodes
        by_local = {f"s{n.order}": n for n in net.nodes}
        const = {f"__k{n.order}": n for n in net.nodes if n.kind == "const"}

        def code_of(sig: object) -> str:
            node = net.node_of(sig)
            assert isinstance(node, Node)
            return f"__k{node.order}" if node.kind == "const" else f"s{node.order}"

        def names(py: str) -> tuple[str, CType]:
            n = by_local.get(py) or const.get(py)
            if n is None:
                if py.startswith("__thunk"):
                    raise Refused("the C back end cannot compile a plan's (scheme ...) step")
                raise KeyError(py)
            return nodes.ref(n), self.types[id(n)]

        def slot(j: int) -> tuple[str, CType]:
            return self.state[j].name, self.state[j].ctype

        def local_lines(part: object) -> list[Code]:
            return [Code("__node", n) for n in local.pop(part, ())]

        tr = Translator(names, slot, self._local_lines, self.single)
        blocks: list[list[str]] = []
        for linked in net.machines:
            for element in linked.names():
                emission = Emission(
                    code_of,
                    lambda sig: self.state_slot[id(net.node_of(sig))],
                    _no_object,
                    local_lines,
                )
                codes = linked.emit_element(element, emission)
                blocks.append(tr.block(codes, _where(net, element)))
        text = "\n".join(x for b in blocks for x in b)
        head = []
        if re.search(r"\bps\b", text):
            head.append("    int ps = 0;  /* the plan state being run */")
        if re.search(r"\bnow\b", text):
            head.append(f"    grl_real now = time * {nodes.lit(1000.0, 'real')};  /* ms */")
        for f in tr.deferred.values():
            t = next(s.ctype for s in self.state if s.name == f)
            if t.shape:
                head.append(f"    bool w_set_{f} = false; {nodes.ctype(t)} w_{f}[{t.n}];")
            else:
                head.append(f"    bool w_set_{f} = false; {nodes.ctype(t)} w_{f} = 0;")
        tail = []
        for f in tr.deferred.values():
            t = next(s.ctype for s in self.state if s.name == f)
            copy = (
                f"for (int i = 0; i < {t.n}; i++) nx.{f}[i] = w_{f}[i];"
                if t.shape
                else f"nx.{f} = w_{f};"
            )
            tail.append(f"    if (w_set_{f}) {{ {copy} }}")
        return head, blocks, tail

    # --- the text ---------------------------------------------------------------------

    def _struct_field(self, f: Field) -> str:
        ct = self.nodes.ctype(f.ctype)
        dims = f"[{f.ctype.n}]" if f.ctype.shape else ""
        where = f"  {f.where}" if f.where else ""
        return f"    {ct} {f.name}{dims};  /* {comment(f'{f.label}{where}')} */"

    def _output_field(self, o: Output, indent: str) -> list[str]:
        if o.fields:
            inner = [x for p in o.fields for x in self._output_field(p, indent + "    ")]
            head = f"{indent}struct {{  /* {comment(f'{o.name}: {o.group}')} */"
            return [head, *inner, f"{indent}}} {o.cname};"]
        assert o.ctype is not None
        dims = f"[{o.ctype.n}]" if o.ctype.shape else ""
        return [f"{indent}{self.nodes.ctype(o.ctype)} {o.cname}{dims};  /* {comment(o.name)} */"]

    def _header(self, outputs: list[Output]) -> str:
        p, guard = self.name, self.name.upper() + "_H"
        real = "float" if self.single else "double"
        state = [self._struct_field(f) for f in self.state]
        state.append("    int64_t grl_cycle;  /* the cycle counter (the signal cycle) */")
        inputs = [self._struct_field(f) for f in self.inputs] or ["    char unused;"]
        outs = [x for o in outputs for x in self._output_field(o, "    ")] or ["    char unused;"]
        return "\n".join(
            [
                f"/* {p}.h: generated by grl from {comment(self.source_name)}; do not edit. */",
                f"#ifndef {guard}",
                f"#define {guard}",
                "#include <stdbool.h>",
                "#include <stdint.h>",
                "",
                "#ifndef GRL_REAL",
                "#define GRL_REAL",
                f"typedef {real} grl_real;",
                "#endif",
                "",
                f"typedef struct {p}_state {{",
                *state,
                f"}} {p}_state;",
                "",
                f"typedef struct {p}_inputs {{",
                *inputs,
                f"}} {p}_inputs;",
                "",
                f"typedef struct {p}_outputs {{",
                *outs,
                f"}} {p}_outputs;",
                "",
                "/* The state before cycle 0. */",
                f"void {p}_init({p}_state *st);",
                "/* One cycle: reads the inputs and the committed state, writes the outputs,",
                " * commits the next state. 0, or the number of the error that stopped the",
                " * cycle (nothing committed): its text is NAME_error's. */",
                f"int {p}_step({p}_state *st, const {p}_inputs *in, {p}_outputs *out,",
                "        double time, double dt);",
                '/* The text of error `code` (file:line:col: message), or "" for 0 (and for',
                "   every code when compiled with -DGRL_NO_ERROR_TEXTS). */",
                f"const char *{p}_error(int code);",
                "/* The inputs as the program's defaults give them. */",
                f"void {p}_default_inputs({p}_inputs *in);",
                "",
                f"#endif  /* {guard} */",
                "",
            ]
        )

    def _init(self) -> list[str]:
        out = []
        for f, value in zip(self.state, self.initial):
            out += self._assign(f"st->{f.name}", f.ctype, value, f.none_is_nan)
        out.append("    st->grl_cycle = 0;")
        return out

    def _assign(self, target: str, t: CType, value: object, none_is_nan: bool = False) -> list[str]:
        if value is None and none_is_nan:
            return [f"    {target} = {self.nodes.lit(math.nan, 'real')};"]
        if t.shape:  # a loop, not a line an element: a vector may have a million
            items = [self.nodes.lit(v, t.kind) for v in value.tolist()]  # type: ignore[attr-defined]
            if len(set(items)) == 1:
                return [f"    for (int i = 0; i < {t.n}; i++) {target}[i] = {items[0]};"]
            table = f"static const {self.nodes.ctype(t)} v[{t.n}] = {{{', '.join(items)}}};"
            copy = f"for (int i = 0; i < {t.n}; i++) {target}[i] = v[i];"
            return [f"    {{ {table}", f"      {copy} }}"]
        of_value(value, None)
        return [f"    {target} = {self.nodes.lit(value, t.kind)};"]

    def _write_outputs(self, o: Output, target: str) -> list[str]:
        if o.fields:
            return [x for p in o.fields for x in self._write_outputs(p, f"{target}.{p.cname}")]
        assert o.node is not None and o.ctype is not None
        nodes = self.nodes
        if o.ctype.shape:
            src = nodes.ref(o.node)
            return [f"    for (int i = 0; i < {o.ctype.n}; i++) {target}[i] = {src}[i];"]
        return [f"    {target} = {nodes.conv(nodes.ref(o.node), nodes.t(o.node), o.ctype.kind)};"]

    def _source(
        self,
        body: list[list[str]],
        updates: list[str],
        elements: tuple[list[str], list[list[str]], list[str]],
        outputs: list[Output],
    ) -> str:
        p = self.name
        writes = [x for o in outputs for x in self._write_outputs(o, f"out->{o.cname}")]
        errors = ", ".join(_c_string(e) for e in ["", *self.errors])
        defaults = []
        for f, n in zip(self.inputs, self.net.inputs):
            defaults += self._assign(f"in->{f.name}", f.ctype, n.value)
        head, blocks, tail = elements
        opening = [
            f"static int {p}_next(const {p}_state *restrict st, {p}_state *restrict nx,",
            f"        const {p}_inputs *in, {p}_outputs *out, double time_s, double dt_s,",
            "        int64_t cycle) {",
            "    const grl_real time = (grl_real)time_s, dt = (grl_real)dt_s;  /* as reals */",
            "    int err = 0;",
            "    (void)st; (void)in; (void)out; (void)time; (void)dt; (void)cycle;",
        ]
        lines = [x for unit in body for x in unit]
        statements = [*lines, *["    " + x for x in updates], *head]
        statements += [x for b in blocks for x in b] + tail
        closing = ["    nx->grl_cycle = cycle + 1;", "    return 0;", "}", ""]
        unused = _unused(lines, [*statements, *writes])
        defs: list[str] = []
        if len(statements) <= large.LINES:
            step = [*opening, *_pointed(statements), *unused, "    if (err) return err;", *writes]
        else:  # a large program: its statements in parts (large.py)
            units = [*body, *[["    " + x] for x in updates], *blocks]
            structs = {
                "state": shapes.fields_of([self._struct_field(f) for f in self.state]),
                "inputs": shapes.fields_of([self._struct_field(f) for f in self.inputs]),
            }
            shared = structs if self.share else None
            defs, main = large.split(p, units, head, tail, [*unused], shared)
            out_defs, writes = large.writes(p, writes)
            defs += out_defs
            step = [*opening, *main, "    if (err) return err;", *writes]
        step += closing
        step += [  # the caller's API: a state updated in place, whole or not at all
            f"int {p}_step({p}_state *st, const {p}_inputs *in, {p}_outputs *out,",
            "        double time_s, double dt_s) {",
            f"    {p}_state nx = *st;  /* the next state: the committed one, then each write */",
            f"    int err = {p}_next(st, &nx, in, out, time_s, dt_s, st->grl_cycle);",
            "    if (!err) *st = nx;",
            "    return err;",
            "}",
        ]
        code = "\n".join(defs + step)
        helpers = prelude(code, self.single)
        used = set(re.findall(r"\bk\d+\b", code))  # a constant whose reader was dropped: none
        consts = [c for c in self.nodes.consts if c.split("[", 1)[0].rsplit(" ", 1)[1] in used]
        return "\n".join(
            [
                f"/* {p}.c: generated by grl from {comment(self.source_name)}; do not edit. */",
                f'#include "{p}.h"',
                "#include <math.h>",
                *(["#include <string.h>  /* memset */"] if defs else []),
                *(["#include <stddef.h>  /* offsetof */"] if "offsetof(" in code else []),
                "",
                *([helpers, ""] if helpers else []),
                *consts,
                "",
                *defs,
                *_error_texts(p, self.errors, errors),
                "",
                f"void {p}_init({p}_state *st) {{",
                *self._init(),
                "}",
                "",
                f"void {p}_default_inputs({p}_inputs *in) {{",
                *(defaults or ["    (void)in;"]),
                "}",
                "",
                *step,
                "",
            ]
        )


def _slot_name(label: str) -> str:
    """A state slot's name from its label: `(previous ...) in c` is `c_previous`."""
    m = re.fullmatch(r"\((\S+) \.\.\.\) in (.+)", label)
    return f"{m.group(2)}_{m.group(1)}" if m else label


def _error_texts(p: str, texts: list[str], joined: str) -> list[str]:
    """The errors' texts and `NAME_error`. -DGRL_NO_ERROR_TEXTS leaves the texts out: a
    board whose compiler keeps constants in RAM (avr-gcc) has little of it."""
    if not texts:
        return ["", f"const char *{p}_error(int code) {{", "    (void)code;", '    return "";', "}"]
    last = len(texts)
    return [
        "#ifndef GRL_NO_ERROR_TEXTS",
        f"static const char *const {p}_errors[] = {{{joined}}};",
        "#endif",
        "",
        f"const char *{p}_error(int code) {{",
        "#ifdef GRL_NO_ERROR_TEXTS",
        "    (void)code;",
        '    return "";',
        "#else",
        f'    return code > 0 && code <= {last} ? {p}_errors[code] : "";',
        "#endif",
        "}",
    ]


def _pointed(lines: list[str]) -> list[str]:
    """The statements writing the next state through the pointer `nx` (the generators
    write `nx.f`, the next state's field)."""
    return [re.sub(r"\bnx\.", "nx->", line) for line in lines]


def _hoisted(line: str, decls: list[str]) -> list[str]:
    """A line of an arm: a declaration's local declared (zero) into `decls`, the line
    left as the assignment of its value (nothing for an array filled by the next line)."""
    split = large.split_declaration(line)
    if split is None:
        return [line]
    declared, assign = split
    decls.append(f"    {declared} = {'{0}' if declared.endswith(']') else '0'};")
    return [assign] if assign else []


def _unused(body: list[str], step: list[str]) -> list[str]:
    """`(void)s12;` for each local of `body` nothing reads: a named signal is computed
    every cycle as in Python (its failure fails the cycle), though no output shows it."""
    text = "\n".join(step)
    uses = Counter(re.findall(r"\bs\d+\b", text))  # one pass: linear in the text
    uses.subtract(re.findall(r"\b(s\d+)\[i\] = ", text))  # a vector's elements set: no read
    out = []
    for line in body:
        m = re.match(r"\s*(?:const )?\w+ \*?(s\d+)\b", line)
        if m and uses[m.group(1)] == 1:
            out.append(f"    (void){m.group(1)};")
    return out


def _no_object(obj: object) -> str:
    return f"__thunk{id(obj)}"


def _where(net: Network, element: str) -> Node | None:
    span = net.spans.get(element)
    return Node("op", element, span) if span is not None or element else None


def _c_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", " ") + '"'
