"""The bundled example programs: found by name (`grl sim wall-follow`), listed, copied.

They live in the source tree's `examples/`; the package reaches them as
`grl/examples` (a link in the source tree, a real folder in a wheel), so a user who
installed grl from a wheel runs them the same way. An example that defines no output
(`go-to.grl`, shared by `(include "go-to.grl")`) is a library: listed apart, and
`grl sim go-to` says so instead of running a program that cannot drive the robot.
"""

from __future__ import annotations

import difflib
import shutil
from functools import cache
from pathlib import Path

from grl.errors import GrlError

EXAMPLES = Path(__file__).resolve().parent / "examples"


def example_names() -> list[str]:
    """The bundled examples' names (file names without `.grl`), sorted; their test files
    (`wall-follow.test.grl`, run by `grl test`) are not examples, though copied with them."""
    from grl.testing.names import is_test_file

    return sorted(p.stem for p in EXAMPLES.glob("*.grl") if not is_test_file(p.name))


def program_names() -> list[str]:
    """The examples to run by themselves: every one that is not a library."""
    return [n for n in example_names() if not is_library(n)]


def library_names() -> list[str]:
    """The examples that are only included by others (they define no output)."""
    return [n for n in example_names() if is_library(n)]


@cache
def is_library(name: str) -> bool:
    """Whether the bundled example `name` is a library: none of its own top-level forms
    is a `define-output`, so run alone it would drive nothing (what it includes does not
    count: a program including go-to.grl is a program)."""
    from grl.reader import read_all
    from grl.reader.datum import Pair, Symbol

    forms = read_all((EXAMPLES / f"{name}.grl").read_text(encoding="utf-8"), f"{name}.grl")
    return not any(isinstance(f, Pair) and f.car is Symbol.intern("define-output") for f in forms)


def describe(name: str) -> str:
    """The example's own summary: the first sentence of its heading comment."""
    words = []
    with open(EXAMPLES / f"{name}.grl", encoding="utf-8") as f:
        for line in f:
            text = line.strip()
            if not text.startswith(";"):
                break
            text = text.lstrip(";").strip()
            if not text.startswith("grl "):  # a command line to try, not prose
                words.append(text)
    heading = " ".join(words).removeprefix(f"{name}.grl:").strip()
    return heading.split(". ", 1)[0].rstrip(".") + "."


def program_path(text: str) -> str:
    """A program to run: the file `text` if it exists, else the bundled example of that
    name (`wall-follow` or `wall-follow.grl`); a path that is neither is left as it is,
    for the reader to report."""
    if Path(text).is_file() or "/" in text:  # a folder (grl compile -o wall-follow) is none
        return text
    name = text.removesuffix(".grl")
    if (EXAMPLES / f"{name}.grl").is_file():
        return str(EXAMPLES / f"{name}.grl")
    close = difflib.get_close_matches(name, example_names(), n=1, cutoff=0.75)
    if close:
        raise GrlError(
            f"cannot read {text}: no such file, nor a bundled example of that name "
            f"(did you mean {close[0]}? grl examples lists them)"
        )
    return text


def library_error(path: str) -> GrlError | None:
    """The error for running a bundled library as a program (`grl sim go-to`), or None."""
    file = Path(path)
    if file.parent.resolve() != EXAMPLES.resolve() or file.suffix != ".grl" or not file.is_file():
        return None
    name = file.stem
    if not is_library(name):
        return None
    users = [n for n in program_names() if f'(include "{name}.grl")' in _text(n)]
    used = f", used by {' and '.join(users)}" if users else ""
    return GrlError(
        f"{name} is a library of the bundled examples{used}: it defines no output, so it "
        f'is not run by itself; include it in a program with (include "{name}.grl")'
    )


def _text(name: str) -> str:
    return (EXAMPLES / f"{name}.grl").read_text(encoding="utf-8")


def copy_examples(folder: str) -> list[str]:
    """Copy every bundled example and the notebook (tour.ipynb) into `folder` (made if
    missing); the files written.

    A file already there is not overwritten: that is the user's own edit."""
    dest = Path(folder)
    if dest.exists() and not dest.is_dir():
        raise GrlError(f"cannot copy the examples into {folder}: it is a file")
    dest.mkdir(parents=True, exist_ok=True)
    written = []
    for src in bundled_files():
        target = dest / src.name
        if target.exists():
            continue
        shutil.copyfile(src, target)
        written.append(str(target))
    return written


def bundled_files() -> list[Path]:
    """What `grl examples --copy` copies: the programs, the libraries, their test files
    and the notebooks."""
    return sorted([*EXAMPLES.glob("*.grl"), *EXAMPLES.glob("*.ipynb")])
