"""`syntax-rules` macros: matching, transcription and renaming for hygiene.

A pattern variable bound under an ellipsis holds an `Ellipsis` of matches, one level
per ellipsis. Every identifier a template introduces is renamed to an `Alias` (one
alias per identifier per expansion), see scope.py for why that gives hygiene.
"""

from __future__ import annotations

from grl.reader.datum import NIL, Pair, Symbol, equal, make_list
from grl.reader.printer import write_string
from grl.scheme.compiler import (
    SPECIAL_FORMS,
    Compiler,
    Macro,
    Node,
    bad_syntax,
    items,
    special,
    syntax_error,
)
from grl.scheme.scope import (
    Alias,
    Identifier,
    Scope,
    identifier_symbol,
    identifiers,
    is_identifier,
    strip,
)
from grl.source import Span

ELLIPSIS = Symbol.intern("...")
UNDERSCORE = Symbol.intern("_")


class Ellipsis:
    """The matches of a pattern variable under an ellipsis."""

    __slots__ = ("items",)

    def __init__(self, items: list[object]) -> None:
        self.items = items


Bindings = dict[Identifier, object]
"""What a match bound: each pattern variable to its form, or to an `Ellipsis` of them."""

Renames = dict[Identifier, Alias]
"""The alias of each identifier one expansion's template introduced."""


class SyntaxRules(Macro):
    """A macro defined by `(syntax-rules (literal ...) (pattern template) ...)`."""

    def __init__(
        self,
        name: str,
        ellipsis: Identifier | None,
        literals: list[Identifier],
        rules: list[tuple[Pair, object]],
        scope: Scope,
    ) -> None:
        self.name = name
        self.ellipsis = ellipsis
        self.literals = literals
        self.rules = rules
        self.scope = scope

    # --- matching ------------------------------------------------------------------

    def is_ellipsis(self, x: object) -> bool:
        if self.ellipsis is None:
            return is_identifier(x) and identifier_symbol(x) is ELLIPSIS and x not in self.literals
        return x is self.ellipsis or (
            is_identifier(x)
            and is_identifier(self.ellipsis)
            and identifier_symbol(x) is identifier_symbol(self.ellipsis)
        )

    def expand(self, form: Pair, use_scope: Scope, compiler: Compiler) -> object:
        for pattern, template in self.rules:
            b: Bindings = {}
            if self.match(pattern.cdr if type(pattern) is Pair else NIL, form.cdr, b, use_scope):
                return self.instantiate(template, b, {})
        raise syntax_error(
            f"{self.name}: no syntax-rules pattern matches {write_string(strip(form))}", form.span
        )

    def match(self, pat: object, x: object, bindings: Bindings, use_scope: Scope) -> bool:
        while True:
            if is_identifier(pat):
                if pat in self.literals:
                    return is_identifier(x) and use_scope.lookup(x) is self.scope.lookup(pat)
                if identifier_symbol(pat) is UNDERSCORE:
                    return True
                bindings[pat] = x
                return True
            if type(pat) is Pair:
                if type(pat.cdr) is Pair and self.is_ellipsis(pat.cdr.car):
                    return self.match_ellipsis(pat.car, pat.cdr.cdr, x, bindings, use_scope)
                if type(x) is not Pair or not self.match(pat.car, x.car, bindings, use_scope):
                    return False
                pat, x = pat.cdr, x.cdr
                continue
            if pat is NIL:
                return x is NIL
            if type(pat) is list:
                return type(x) is list and self.match(
                    make_list(pat), make_list(x), bindings, use_scope
                )
            return equal(strip(pat), strip(x))

    def match_ellipsis(
        self, elem: object, rest: object, x: object, bindings: Bindings, use_scope: Scope
    ) -> bool:
        # (elem ... rest...): rest has a fixed number of pairs; elem takes the others
        need = 0
        r = rest
        while type(r) is Pair:
            need += 1
            r = r.cdr
        xs = []
        p = x
        while type(p) is Pair:
            xs.append(p)
            p = p.cdr
        n = len(xs) - need
        if n < 0:
            return False
        matches = []
        for q in xs[:n]:
            m: Bindings = {}
            if not self.match(elem, q.car, m, use_scope):
                return False
            matches.append(m)
        for v in self.pattern_vars(elem):
            bindings[v] = Ellipsis([m[v] for m in matches])
        tail = xs[n] if n < len(xs) else p
        return self.match(rest, tail, bindings, use_scope)

    def pattern_vars(self, pat: object) -> list[Identifier]:
        out: list[Identifier] = []
        stack = [pat]
        while stack:
            p = stack.pop()
            if is_identifier(p):
                if (
                    p not in self.literals
                    and not self.is_ellipsis(p)
                    and identifier_symbol(p) is not UNDERSCORE
                ):
                    out.append(p)
            elif type(p) is Pair:
                stack.append(p.car)
                stack.append(p.cdr)
            elif type(p) is list:
                stack.extend(p)
        return out

    # --- transcription -------------------------------------------------------------

    def instantiate(
        self, template: object, bindings: Bindings, renames: Renames, escaped: bool = False
    ) -> object:
        if is_identifier(template):
            if template in bindings:
                v = bindings[template]
                if type(v) is Ellipsis:
                    raise syntax_error(
                        f"{self.name}: pattern variable "
                        f"{identifier_symbol(template).name} used without an ellipsis",
                        None,
                    )
                return v
            a = renames.get(template)
            if a is None:
                a = renames[template] = Alias(template, self.scope)
            return a
        if type(template) is Pair:
            if not escaped and self.is_ellipsis(template.car) and type(template.cdr) is Pair:
                return self.instantiate(template.cdr.car, bindings, renames, True)  # (... template)
            out, rest = self.instantiate_elements(template, bindings, renames, escaped)
            tail = self.instantiate(rest, bindings, renames, escaped) if rest is not NIL else NIL
            return make_list(out, tail)
        if type(template) is list:
            # #(element ...): (... template) is a list template, not a vector's elements
            return self.instantiate_elements(make_list(template), bindings, renames, escaped)[0]
        return template

    def instantiate_elements(
        self, template: object, bindings: Bindings, renames: Renames, escaped: bool
    ) -> tuple[list[object], object]:
        """The elements of the list template `t`, each followed by its ellipses, and
        what ends it (NIL, or the template of a dotted tail)."""
        out: list[object] = []
        p = template
        while type(p) is Pair:
            elem = p.car
            p = p.cdr
            depth = 0
            while not escaped and type(p) is Pair and self.is_ellipsis(p.car):
                depth += 1
                p = p.cdr
            if depth == 0:
                out.append(self.instantiate(elem, bindings, renames, escaped))
            else:
                out.extend(self.repeat(elem, depth, bindings, renames))
        return out, p

    def repeat(
        self, elem: object, depth: int, bindings: Bindings, renames: Renames
    ) -> list[object]:
        under = {
            v: e for v in self.pattern_vars(elem) if isinstance(e := bindings.get(v), Ellipsis)
        }
        if not under:
            raise syntax_error(
                f"{self.name}: no pattern variable under the ellipsis in "
                f"template {write_string(strip(elem))}",
                None,
            )
        lengths = {len(e.items) for e in under.values()}
        if len(lengths) > 1:
            raise syntax_error(
                f"{self.name}: pattern variables under one ellipsis matched "
                "different numbers of forms",
                None,
            )
        out = []
        for i in range(lengths.pop()):
            element_bindings = dict(bindings)
            for v, e in under.items():
                element_bindings[v] = e.items[i]
            if depth == 1:
                out.append(self.instantiate(elem, element_bindings, renames))
            else:
                out.extend(self.repeat(elem, depth - 1, element_bindings, renames))
        return out


def make_syntax_rules(
    c: Compiler, spec: object, scope: Scope, name: str, span: Span | None
) -> Macro:
    """The macro a transformer spec `(syntax-rules ...)` denotes."""
    shape = SPECIAL_FORMS["syntax-rules"].shape
    if type(spec) is not Pair or c.keyword(spec.car, scope) is not SPECIAL_FORMS["syntax-rules"]:
        raise syntax_error(
            f"define-syntax: {name}: the transformer must be a (syntax-rules ...) form", span
        )
    parts = items(spec, shape, span)
    ellipsis = parts[1][0] if len(parts) >= 2 else None
    if is_identifier(ellipsis):
        parts = parts[1:]
    else:
        ellipsis = None
    if len(parts) < 2:
        raise bad_syntax(spec, shape, span, "missing literals list")
    literals = identifiers([x for x, _ in items(parts[1][0], shape, span)])
    if literals is None:
        raise bad_syntax(spec, shape, span, "literals must be identifiers")
    rules = []
    for r, rspan in parts[2:]:
        rp = items(r, shape, rspan or span) if type(r) is Pair else []
        pattern = rp[0][0] if len(rp) == 2 else None
        if type(pattern) is not Pair:
            raise bad_syntax(spec, shape, rspan or span, "each rule must be (pattern template)")
        rules.append((pattern, rp[1][0]))
    return SyntaxRules(name, ellipsis, literals, rules, scope)


@special("syntax-rules", "(syntax-rules (literal ...) (pattern template) ...)")
def _syntax_rules(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
    raise syntax_error(
        "syntax-rules: bad syntax (only allowed as the transformer of "
        "define-syntax, let-syntax or letrec-syntax)",
        span,
    )
