"""The bundled example programs: found by name (`grl sim wall-follow`), listed, copied.

They live in the source tree's `examples/`; the package reaches them as
`grl/examples` (a link in the source tree, a real folder in a wheel), so a user who
installed grl from a wheel runs them the same way.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from grl.errors import GrlError

EXAMPLES = Path(__file__).resolve().parent / "examples"


def example_names() -> list[str]:
    """The bundled examples' names (file names without `.grl`), sorted."""
    return sorted(p.stem for p in EXAMPLES.glob("*.grl"))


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
    if Path(text).exists() or "/" in text:
        return text
    name = text.removesuffix(".grl")
    if (EXAMPLES / f"{name}.grl").is_file():
        return str(EXAMPLES / f"{name}.grl")
    return text


def copy_examples(folder: str) -> list[str]:
    """Copy every bundled example into `folder` (made if missing); the files written.

    A file already there is not overwritten: that is the user's own edit."""
    dest = Path(folder)
    if dest.exists() and not dest.is_dir():
        raise GrlError(f"cannot copy the examples into {folder}: it is a file")
    dest.mkdir(parents=True, exist_ok=True)
    written = []
    for src in sorted(EXAMPLES.glob("*.grl")):
        target = dest / src.name
        if target.exists():
            continue
        shutil.copyfile(src, target)
        written.append(str(target))
    return written
