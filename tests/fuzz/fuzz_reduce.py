"""Cases for the fuzz suite, and what it says about the failing ones: each kind of
failure once, with its program cut down to the few forms that still fail the same way."""

from __future__ import annotations

import random
import time
from collections import Counter, defaultdict
from dataclasses import dataclass

from fuzz_cases import FAILURES
from fuzz_mutations import Token, mutate, names, render, seeds, tokenize


@dataclass(frozen=True)
class Profile:
    """How much fuzzing: cases per seed program for each mode, cycles per case, limits."""

    cases: dict[str, int]
    cycles: int
    soft: float  # CPU seconds a phase of a case may take before it is stopped (fuzz_pool)
    hard: float  # wall seconds before a case that does not answer is killed
    mutations: int  # at most this many mutations per case


PROFILES = {
    # 9 seed programs (8 for redefine): 2,200 cases, about half a minute on two cores
    "ci": Profile(
        {"eval": 150, "check": 50, "redefine": 50}, cycles=60, soft=1.5, hard=60.0, mutations=2
    ),
    # pytest --slow: about 60,000 cases, longer runs and more mutations per case
    "slow": Profile(
        {"eval": 4000, "check": 1000, "redefine": 1600},
        cycles=300,
        soft=5.0,
        hard=120.0,
        mutations=4,
    ),
}


def make_cases(mode: str, profile: Profile, seed: str) -> list[dict]:
    """The cases of one mode: the same list for the same seed, on every machine."""
    pool = names()
    out = []
    for source, text in seeds().items():
        if mode == "redefine" and not runs_no_scheme(text):
            continue
        for i in range(profile.cases[mode]):
            key = f"{seed}:{mode}:{source}:{i}"
            mutated, what = mutate(text, random.Random(key), pool, profile.mutations)
            case = {
                "id": key,
                "mode": mode,
                "source": source,
                "text": mutated,
                "mutations": what,
                "seed": key,
                "cycles": profile.cycles,
                "soft": profile.soft,
                "hard": profile.hard,
            }
            if mode == "redefine":
                case["original"] = text
            if mode == "eval" and i % 2:
                case["load"] = True  # Runtime.load of a file, not eval of the text
            out.append(case)
    return out


def runs_no_scheme(text: str) -> bool:
    """Whether the program's network calls no Scheme procedure at run time (what the
    redefine mode needs, see fuzz_cases._redefine): no lift, no vector-reduce."""
    return "(lift" not in text and "(vector-reduce" not in text


def signature(result: dict) -> str:
    """What kind of failure a result is: two cases with one signature are one bug."""
    status = result["status"]
    if status == "escape":
        return f"escape: {result['signature']}"
    if status == "hang":
        return f"hang in {result.get('where')} (phase {result.get('phase')})"
    if status == "violation":
        return f"violation in {result.get('phase')}: {result['detail'].split(':')[0][:60]}"
    return f"{status}: {result.get('detail', '')}"


def summary(mode: str, results: list[dict], seconds: float) -> str:
    """One paragraph of figures: cases, each status, errors without a location."""
    counts = Counter(r["status"] for r in results)
    errors = [r["error"] for r in results if "error" in r]
    unlocated = Counter(e["class"] for e in errors if not e["located"])
    parts = ", ".join(f"{k} {counts[k]}" for k in sorted(counts))
    slowest = max((r.get("cpu", 0.0) for r in results if r["status"] != "timeout"), default=0)
    line = (
        f"fuzz {mode}: {len(results)} cases in {seconds:.1f} s: {parts}; slowest case "
        f"that finished {slowest:.2f} s of CPU"
    )
    if unlocated:
        samples = sorted({e["first_line"] for e in errors if not e["located"]})[:3]
        line += (
            f"; errors without a location: {sum(unlocated.values())} "
            f"({', '.join(f'{k} {v}' for k, v in unlocated.most_common())}), e.g. "
            + " | ".join(samples)
        )
    return line


def report_failures(pool, cases: list[dict], results: list[dict], most: int = 10) -> str:
    """Each kind of failure with how often it happened and one reduced reproducer."""
    groups: dict[str, list[int]] = defaultdict(list)
    for i, r in enumerate(results):
        if r["status"] in FAILURES:
            groups[signature(r)].append(i)
    lines = []
    for sig, idx in sorted(groups.items(), key=lambda g: -len(g[1]))[:most]:
        i = min(idx, key=lambda j: len(cases[j]["text"]))
        case, result = cases[i], results[i]
        small = reduce(pool, case, sig)
        lines.append(
            f"- {sig}: {len(idx)} case(s), e.g. {case['id']} ({'; '.join(case['mutations'])})"
        )
        if result["status"] == "escape":
            lines.append(f"  {result['type']}: {result['message']}")
            lines.extend(f"    {f}" for f in result["frames"][-4:])
        elif "detail" in result:
            lines.append(f"  {result['detail']}")
        where = (
            f"evaluated over {case['source']}"
            if case["mode"] == "redefine"
            else f"{case['mode']} of"
        )
        lines.append(f"  reduced reproducer ({where}):")
        lines.extend(f"    {line}" for line in small.strip().splitlines())
    if len(groups) > most:
        lines.append(f"... and {len(groups) - most} more kinds of failure")
    return "\n".join(lines)


def _tidy(tokens: list[Token]) -> list[Token]:
    """The tokens with comments gone: a newline before each top-level form."""
    out, depth = [], 0
    for t in tokens:
        out.append(
            Token(
                t.kind,
                t.text,
                ("\n" if out else "")
                if depth == 0
                else ("" if t.kind == "close" or out[-1].kind in ("open", "quote") else " "),
            )
        )
        depth += (t.kind == "open") - (t.kind == "close")
    return out


def reduce(pool, case: dict, sig: str, seconds: float = 40.0) -> str:
    """`case`'s program with as many expressions removed as keeps the failure `sig`:
    whole expressions (largest first), so that the parentheses stay balanced. The
    candidates are tried a few at a time on the pool; it stops after `seconds`."""
    tokens, _ = tokenize(case["text"])
    stop = time.monotonic() + seconds

    def failing(candidates: list[list[Token]]) -> list[Token] | None:
        results = pool.run([{**case, "text": render(c)} for c in candidates], batch=1)
        for c, r in zip(candidates, results):
            if r["status"] in FAILURES and signature(r) == sig:
                return c
        return None

    tokens = failing([_tidy(tokens)]) or tokens
    progress = True
    while progress and time.monotonic() < stop:
        progress = False
        spans = sorted(_spans(tokens), key=lambda s: s[0] - s[1])  # largest first
        width = 2 * pool.jobs
        for k in range(0, len(spans), width):
            if time.monotonic() >= stop:
                break
            candidates = [tokens[:a] + tokens[b:] for a, b in spans[k : k + width]]
            smaller = failing([c for c in candidates if c])
            if smaller is not None:
                tokens, progress = smaller, True
                break
    return render(tokens)


def _spans(tokens: list[Token]) -> list[tuple[int, int]]:
    """Every complete expression as [start, end): lists with any quote marks before
    them, and atoms."""
    stack, spans = [], []
    for i, t in enumerate(tokens):
        if t.kind == "open":
            stack.append(i)
        elif t.kind == "close" and stack:
            spans.append((stack.pop(), i + 1))
        elif t.kind not in ("close", "quote"):
            spans.append((i, i + 1))
    return [(a - 1 if a and tokens[a - 1].kind == "quote" else a, b) for a, b in spans]
