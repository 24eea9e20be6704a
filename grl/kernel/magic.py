"""`%load_ext grl`, then `%%grl [--runtime NAME]` cells: GRL in a Python notebook.

A `%%grl` cell is one transaction (`Runtime.eval`) on the `grl.Runtime` bound to NAME
in the notebook's namespace (default `rt`, made on first use), so Python cells around
it read the program (`rt.value`, `rt.trace(...).to_frame()`) and drive it (`rt.step`,
a `Simulation`). A mistake in the GRL is shown as its located message and excerpt,
without a Python traceback.
"""

from __future__ import annotations

import argparse
import shlex

from grl import GrlError


class GrlCellError(Exception):
    """A %%grl cell's GrlError, which IPython shows as the error's own text."""

    def __init__(self, error: GrlError) -> None:
        super().__init__(error.sentence())
        self.error = error

    def _render_traceback_(self) -> list[str]:  # IPython's hook for a custom traceback
        return self.error.format().splitlines()


class Shown:
    """A cell's value, shown as the REPL shows it (`.value` is the value itself)."""

    def __init__(self, value: object, text: str) -> None:
        self.value = value
        self.text = text

    def __repr__(self) -> str:
        return self.text


def _arguments(line: str) -> argparse.Namespace:
    p = argparse.ArgumentParser(prog="%%grl", add_help=False, exit_on_error=False)
    p.add_argument("--runtime", default="rt")
    try:
        args, extra = p.parse_known_args(shlex.split(line))
    except (argparse.ArgumentError, ValueError) as e:
        raise GrlError(f"%%grl: {e} (usage: %%grl [--runtime NAME])") from None
    if extra:
        raise GrlError(
            f"%%grl: unknown arguments {' '.join(extra)} (usage: %%grl [--runtime NAME])"
        )
    if not args.runtime.isidentifier():
        raise GrlError(f"%%grl: --runtime wants a Python name, not {args.runtime!r}")
    return args


class GrlMagic:
    """The `%%grl` cell magic of one IPython shell."""

    def __init__(self, shell) -> None:
        self.shell = shell
        self.cells = 0

    def __call__(self, line: str, cell: str) -> Shown | None:
        from grl import Runtime
        from grl.reader import UNSPECIFIED, write_string

        try:
            args = _arguments(line)
            rt = self.shell.user_ns.get(args.runtime)
            if rt is None:
                rt = self.shell.user_ns[args.runtime] = Runtime()
            elif not isinstance(rt, Runtime):
                raise GrlError(f"%%grl: {args.runtime} is a {type(rt).__name__}, not a grl.Runtime")
            self.cells += 1
            # a blank first line for the %%grl line: a location is the cell's own line
            value = rt.eval("\n" + cell, source=f"<grl-cell-{self.cells}>")
        except GrlError as e:
            raise GrlCellError(e) from None
        if value is UNSPECIFIED or value is None or _ends_in_definition(cell):
            return None
        text = write_string(value)
        name = getattr(value, "name", None)
        if name and name in rt.names():
            try:
                text += f" = {write_string(rt.value(name))}"
            except GrlError:
                pass
        return Shown(value, text)


def _ends_in_definition(text: str) -> bool:
    from grl.reader import read_all

    forms = read_all(text, "<grl-cell>")
    head = getattr(forms[-1], "car", None) if forms else None
    return getattr(head, "name", "").startswith("define")


def load_ipython_extension(ipython) -> None:
    """Register `%%grl`, and show a matplotlib Figure (`Simulation.plot()`) inline even
    where pyplot was never imported."""
    ipython.register_magic_function(GrlMagic(ipython), magic_kind="cell", magic_name="grl")
    png = ipython.display_formatter.formatters["image/png"]
    try:
        png.lookup_by_type("matplotlib.figure.Figure")
    except KeyError:
        png.for_type_by_name("matplotlib.figure", "Figure", _figure_png)


def _figure_png(fig) -> bytes:
    import io

    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=80, bbox_inches="tight")
    return out.getvalue()
