"""What the plan forms write their Scheme code with: the context they work on
(`PlanContext`), the `Syntax` a plan form's entry (vocabulary.py) is handed, and the
code that builds a `Step` when the plan is defined (`compile_step`, `make_step`)."""

from __future__ import annotations

from collections.abc import Callable, Iterable

from grl.reader.datum import NIL, EmptyList, MString, Pair
from grl.reader.printer import write_string
from grl.scheme.compiler import Compiler, items, syntax_error
from grl.scheme.scope import identifier_symbol, is_identifier
from grl.signals.lifting import as_signal
from grl.signals.signal import GroupType
from grl.signals.table import SignalTable
from grl.source import Span

from . import vocabulary
from .model import Step
from .vocabulary import scheme_form, steps_of


class PlanContext:
    """What the plan forms work on: the signal table, the behavior group type (an action
    is a behavior), and each plan name's number of definitions so far."""

    __slots__ = ("table", "behavior_type", "versions")

    def __init__(self, table: SignalTable, behavior_type: GroupType) -> None:
        self.table = table
        self.behavior_type = behavior_type
        self.versions: dict[str, int] = {}


def quote(c: Compiler, value: object) -> Pair:
    """(quote value): a Python object embedded in generated Scheme code."""
    return scheme_form([c.alias("quote"), value])


def call_of(c: Compiler, fn: Callable[..., object], *args: object) -> Pair:
    return scheme_form([quote(c, fn), *args])


def make_step(
    kind: MString | str,
    span: Span | None,
    target: object,
    exprs: Pair | EmptyList,
    body: object = NIL,
    alt: object = NIL,
) -> Step:
    kind = kind.s if isinstance(kind, MString) else kind
    values = [x if kind == "scheme" else as_signal(x) for x in exprs]
    return Step(
        kind,
        span,
        target if not isinstance(target, MString) else target.s,
        values,
        steps_of(body),
        steps_of(alt),
    )


class Syntax:
    """What a plan form's `syntax` (vocabulary.py) is handed: the form, its `head`
    name, its `args` and `span`, the names of the plan's own registers in scope
    (`local`), and the helpers that write the Scheme code building its Step."""

    __slots__ = ("ctx", "c", "form", "head", "args", "span", "local")

    def __init__(
        self, ctx: PlanContext, c: Compiler, form: Pair, span: Span | None, local: set[str]
    ) -> None:
        self.ctx, self.c, self.form, self.span, self.local = ctx, c, form, span, local
        assert is_identifier(form.car)  # compile_step checked it
        self.head = identifier_symbol(form.car).name
        self.args = [p for p, _ in items(form, "(plan-form ...)", span)[1:]]

    def alias(self, name: str) -> object:
        """An identifier for a global name (lambda, list, begin) user code cannot shadow."""
        return self.c.alias(name)

    def quote(self, value: object) -> Pair:
        return quote(self.c, value)

    def error(self, message: str) -> Exception:
        """A syntax error at the form, to raise."""
        return syntax_error(message, self.span)

    def need(self, n: int, what: str) -> None:
        """Refuse the form unless it has `n` arguments; `what` is its shape."""
        if len(self.args) != n:
            raise syntax_error(f"{self.head}: bad syntax in plan (expected {what})", self.span)

    def compile(self, form: object, local: set[str] | None = None) -> Pair:
        """The code building the Step of the plan form `form` (a sub-form)."""
        return compile_step(
            self.ctx, self.c, form, self.span, self.local if local is None else local
        )

    def steps(self, forms: Iterable[object]) -> Pair:
        """The code building the list of the Steps of `forms`."""
        return scheme_form([self.alias("list"), *[self.compile(f) for f in forms]])

    def step_of(
        self,
        kind: str,
        target: object,
        exprs: list[object],
        body: Iterable[object] = (),
        alt: Iterable[object] = (),
    ) -> Pair:
        """The code building `Step(kind, span, target, exprs, body, alt)`: `exprs` are
        evaluated to signals, `body` and `alt` are plan forms."""
        return call_of(
            self.c,
            make_step,
            MString(kind),
            self.quote(self.span),
            target,
            scheme_form([self.alias("list"), *exprs]),
            self.steps(body),
            self.steps(alt),
        )

    def build(self, fn: Callable[..., Step], *forms: object) -> Pair:
        """The code calling `fn(ctx, span, *values of forms)` when the plan is defined,
        which returns the Step (`vocabulary.register(ctx, ...)` gives it registers)."""
        return call_of(self.c, fn, self.quote(self.ctx), self.quote(self.span), *forms)


def compile_step(
    ctx: PlanContext, c: Compiler, x: object, span: Span | None, local: set[str]
) -> Pair:
    """Scheme code that builds the Step for plan form `x`."""
    span = x.span if type(x) is Pair and x.span else span
    if type(x) is not Pair or not is_identifier(x.car):
        raise syntax_error(
            f"plan form expected, got {write_string(x)}: a plan body is "
            "made of calls of actions and plans and the plan forms",
            span,
        )
    s = Syntax(ctx, c, x, span, local)
    return vocabulary.FORMS.get(s.head, vocabulary.CALL).syntax(s)
