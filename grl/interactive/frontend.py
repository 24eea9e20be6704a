"""What a front end renders: the session hands it lines, results, errors and pictures.

The default writes everything as text (a script, a test, the REPL, which prints above its
prompt); the kernel turns each into a Jupyter message (grl/kernel/frontend.py).
"""

from __future__ import annotations

import base64
import os
import tempfile
from collections.abc import Callable

from grl import GrlError

# a rich output's file suffix, for a front end that can only say where it saved it
SUFFIXES = {"image/png": ".png", "image/svg+xml": ".svg"}


class Frontend:
    """Text output through `write` (default `print`). `rich`: the front end shows
    pictures where they are (a notebook), so a command may make one unasked."""

    rich = False

    def __init__(self, write: Callable[[str], None] = print) -> None:
        self.write = write
        self.pictures = 0

    def result(self, text: str) -> None:
        """What an input evaluated to, as the REPL writes it."""
        self.write(text)

    def error(self, e: GrlError) -> None:
        """An input's or a cycle's error (the session has counted and kept it)."""
        self.write(e.format())

    def display(self, data: dict[str, str]) -> None:
        """A rich output, {MIME type: data} as Jupyter's display_data has it.

        Text shows its `text/plain`; a picture is saved to a file in the temporary folder
        and its name said, so `,plot` works in a terminal too."""
        for mime, suffix in SUFFIXES.items():
            if mime in data:
                self.pictures += 1
                fd, path = tempfile.mkstemp(prefix=f"grl-{self.pictures}-", suffix=suffix)
                body = data[mime]
                with os.fdopen(fd, "wb") as f:
                    f.write(base64.b64decode(body) if mime == "image/png" else body.encode())
                self.write(f"{data.get('text/plain', 'a picture')}: saved to {path}")
                return
        self.write(data.get("text/plain", ""))
