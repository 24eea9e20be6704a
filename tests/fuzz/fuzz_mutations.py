"""Mutated GRL programs for the fuzz suite: the examples, changed a few tokens at a time.

A seed program is split into tokens (parentheses, strings, numbers, identifiers, ...)
with the text between them (space and comments) kept, so that a mutation changes only
what it names and the line numbers of the rest stay put. Every case is generated from
its own `random.Random` seeded by a string, so the same seed gives the same cases on
every machine and in every order.
"""

from __future__ import annotations

import random
import re
from dataclasses import dataclass
from pathlib import Path

from grl.testing.names import is_test_file

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
SEEDS = Path(__file__).resolve().parent / "seeds"

EXTREME_NUMBERS = [
    "99999999999999999999",
    "+nan.0",
    "+inf.0",
    "-inf.0",
    "1e308",
    "0",
    "-1",
    "-0.0",
    "5e-324",
    "1/3",
    "123456789012345678901234567890123456789",
    "-99999999999999999999.5",
    "#e1e30",
    "100000000",
]
"""What a number of the program may become: huge, not finite, zero, negative, exact."""

PLAN_AND_SCHEME_FORMS = [
    "sleep",
    "wait",
    "wait-action",
    "while",
    "scheme",
    "set!",
    "trigger-when",
    "terminate-when",
    "initially-running?",
    "let",
    "let*",
    "if",
    "cond",
    "case",
    "when",
    "unless",
    "and",
    "or",
    "begin",
    "lambda",
    "define",
    "quote",
    "do",
    "vector",
    "vector-ref",
    "vector-length",
    "make-vector",
    "list",
    "apply",
    "include",
    "exit",
    "emergency-exit",
]
"""Names a mutation may put in place of an identifier besides the run-time primitives and
the GRL forms that a Runtime binds (those are read from the running code, see `names`)."""

_TOKEN = re.compile(
    r"""
    (?P<space>\s+|;[^\n]*|\#\|(?:.|\n)*?\|\#)
  | (?P<string>"(?:[^"\\]|\\.)*")
  | (?P<open>\#u8\(|\#\(|\()
  | (?P<close>\))
  | (?P<quote>,@|[`',])
  | (?P<char>\#\\(?:[A-Za-z]+|.))
  | (?P<atom>[^\s()";']+)
""",
    re.VERBOSE,
)

_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$|^[+-](inf|nan)\.0$")


@dataclass(frozen=True)
class Token:
    kind: str  # open, close, string, quote, char, number, bool, ident
    text: str
    before: str  # the space and comments before it


def tokenize(text: str) -> tuple[list[Token], str]:
    """The tokens of `text` and the trailing space; `render` gives the text back."""
    tokens: list[Token] = []
    before = ""
    for m in _TOKEN.finditer(text):
        kind, value = m.lastgroup, m.group()
        if kind == "space":
            before += value
            continue
        if kind == "atom":
            kind = (
                "number"
                if _NUMBER.match(value)
                else "bool"
                if value in ("#t", "#f", "#true", "#false")
                else "ident"
            )
        tokens.append(Token(kind, value, before))
        before = ""
    return tokens, before


def render(tokens: list[Token], trailing: str = "\n") -> str:
    out = []
    for t in tokens:
        sep = t.before
        # tokens must stay apart where they were apart: a deleted space would glue them
        if not sep and out and t.kind != "close" and out[-1][-1:] not in ("(", "'", "`", ","):
            sep = " "
        out.append(sep + t.text)
    return "".join(out) + trailing


_INCLUDE = re.compile(r'^\(include "([^"]+)"\)[^\n]*$', re.MULTILINE)


def seed_text(path: Path) -> str:
    """The program at `path` with its top-level `(include "file")` lines replaced by the
    included text, so that a mutation may hit the included code too and a reproducer
    stands on its own."""
    text = path.read_text(encoding="utf-8")
    return _INCLUDE.sub(lambda m: seed_text(path.parent / m.group(1)).rstrip("\n"), text)


def seeds() -> dict[str, str]:
    """Every example program (includes spliced in) and the fuzz suite's own seeds
    (seeds/: compile-time loops and recursion, and the forms the examples leave out),
    by path from the repository's root."""
    programs = [p for p in EXAMPLES.glob("*.grl") if not is_test_file(p.name)]  # not grl test's
    paths = sorted(programs) + sorted(SEEDS.glob("*.grl"))
    return {p.relative_to(ROOT).as_posix(): seed_text(p) for p in paths}


def names() -> list[str]:
    """The run-time primitives, the GRL forms a Runtime binds, and some Scheme and plan
    forms: the names an identifier may be replaced by."""
    from grl import Runtime
    from grl.compiler.operators import OPERATORS
    from grl.scheme import Interpreter

    grl_forms = set(Runtime().interp.globals) - set(Interpreter().globals)
    out = {s.name for s in grl_forms}
    out |= set(OPERATORS) - {"call"}  # (a lifted call's node: no Scheme name)
    out |= set(PLAN_AND_SCHEME_FORMS)
    return sorted(out)


# --- mutations -------------------------------------------------------------------------


def _matching(tokens: list[Token]) -> dict[int, int]:
    """Index of each open token -> index of its close token (balanced pairs only)."""
    stack, pairs = [], {}
    for i, t in enumerate(tokens):
        if t.kind == "open":
            stack.append(i)
        elif t.kind == "close" and stack:
            pairs[stack.pop()] = i
    return pairs


def _subtrees(tokens: list[Token]) -> list[tuple[int, int]]:
    """Spans [i, j) of complete expressions: lists and atoms (not quote marks)."""
    spans = [(i, j + 1) for i, j in _matching(tokens).items()]
    spans += [(i, i + 1) for i, t in enumerate(tokens) if t.kind not in ("open", "close", "quote")]
    return sorted(spans)


def _at(tokens: list[Token], i: int) -> str:
    if i >= len(tokens):
        return "the end"
    text = "".join(t.before + t.text for t in tokens[:i]) + tokens[i].before
    return f"line {text.count(chr(10)) + 1}"


def _respaced(t: Token, before: str | None = None) -> Token:
    return Token(t.kind, t.text, t.before if before is None else before)


def _pick(rng: random.Random, tokens: list[Token], kinds: tuple[str, ...]) -> int | None:
    where = [i for i, t in enumerate(tokens) if t.kind in kinds]
    return rng.choice(where) if where else None


def mutate_once(
    rng: random.Random, tokens: list[Token], pool: list[str]
) -> tuple[list[Token], str]:
    """One mutation of `tokens`; the new tokens and a description of what changed."""
    kind = rng.choices(
        [
            "delete",
            "insert",
            "swap",
            "number",
            "ident-file",
            "ident-name",
            "paren-drop",
            "paren-add",
            "subtree-replace",
            "subtree-swap",
        ],
        weights=[1, 1, 1, 2.5, 2, 2.5, 0.5, 0.5, 1.5, 0.5],
    )[0]
    t = list(tokens)
    # token deletion, insertion and swap mostly leave the parentheses alone: the reader
    # has a fuzz suite of its own, and a program that does not read tests little else
    atoms = ("number", "ident", "bool", "string", "char", "quote")
    kinds = atoms if rng.random() < 0.8 else atoms + ("open", "close")
    if kind == "delete" and (i := _pick(rng, t, kinds)) is not None:
        gone = t.pop(i)
        if i < len(t):
            t[i] = _respaced(t[i], gone.before + t[i].before or " ")
        return t, f"delete {gone.text!r} at {_at(tokens, i)}"
    if kind == "insert" and (j := _pick(rng, tokens, kinds)) is not None:
        i = rng.randrange(len(t) + 1)
        new = Token(**{**tokens[j].__dict__, "before": " "})
        t.insert(i, new)
        return t, f"insert {new.text!r} at {_at(tokens, min(i, len(tokens) - 1))}"
    if kind == "swap":
        i, j = _pick(rng, t, kinds), _pick(rng, t, kinds)
        if i is not None and i != j:
            t[i] = _respaced(tokens[j], tokens[i].before)
            t[j] = _respaced(tokens[i], tokens[j].before)
            return t, (
                f"swap {tokens[i].text!r} at {_at(tokens, i)} with {tokens[j].text!r} "
                f"at {_at(tokens, j)}"
            )
    if kind == "number":  # mostly a number of the program, sometimes any atom
        i = _pick(rng, t, ("number",) if rng.random() < 0.75 else ("number", "ident", "bool"))
        if i is not None:
            new = rng.choice(EXTREME_NUMBERS)
            t[i] = Token("number", new, t[i].before)
            return t, f"number {tokens[i].text} -> {new} at {_at(tokens, i)}"
    if kind == "ident-file":
        i = _pick(rng, t, ("ident",))
        if i is not None:
            new = t[_pick(rng, t, ("ident",))].text
            t[i] = Token("ident", new, t[i].before)
            return t, f"identifier {tokens[i].text} -> {new} at {_at(tokens, i)}"
    if kind == "ident-name":
        i = _pick(rng, t, ("ident",))
        if i is not None:
            new = rng.choice(pool)
            t[i] = Token("ident", new, t[i].before)
            return t, f"identifier {tokens[i].text} -> {new} at {_at(tokens, i)}"
    if kind == "paren-drop":
        i = _pick(rng, t, ("open", "close"))
        if i is not None:
            gone = t.pop(i)
            if i < len(t):
                t[i] = _respaced(t[i], gone.before + t[i].before or " ")
            return t, f"drop {gone.text!r} at {_at(tokens, i)}"
    if kind == "paren-add":
        i = rng.randrange(len(t) + 1)
        paren = rng.choice(["(", ")"])
        t.insert(i, Token("open" if paren == "(" else "close", paren, " "))
        return t, f"add {paren!r} at {_at(tokens, min(i, len(tokens) - 1))}"
    if kind in ("subtree-replace", "subtree-swap"):
        spans = _subtrees(t)
        (a, b), (c, d) = rng.choice(spans), rng.choice(spans)
        if kind == "subtree-replace" and (a, b) != (c, d):
            what = "".join(x.before + x.text for x in t[c:d]).strip()
            piece = [_respaced(t[c], t[a].before), *t[c + 1 : d]]
            t[a:b] = piece
            return t, f"replace the expression at {_at(tokens, a)} by {what[:60]!r}"
        if b <= c or d <= a:  # two expressions that do not overlap
            (a, b), (c, d) = sorted([(a, b), (c, d)])
            first, second = t[a:b], t[c:d]
            new = (
                [_respaced(second[0], first[0].before), *second[1:]]
                + t[b:c]
                + [_respaced(first[0], second[0].before), *first[1:]]
            )
            t[a:d] = new
            return t, f"swap the expressions at {_at(tokens, a)} and {_at(tokens, c)}"
    return mutate_once(rng, tokens, pool)  # that mutation did not apply here: another


def mutate(text: str, rng: random.Random, pool: list[str], most: int = 3) -> tuple[str, list[str]]:
    """`text` with 1 to `most` mutations; the new text and what each mutation did."""
    tokens, trailing = tokenize(text)
    done = []
    for _ in range(rng.randint(1, most)):
        tokens, what = mutate_once(rng, tokens, pool)
        done.append(what)
    return render(tokens, trailing), done
