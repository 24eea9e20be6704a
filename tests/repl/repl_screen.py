"""A terminal for `grl repl` in a pseudo-terminal, enough of a VT100 to read its screen.

prompt_toolkit shows the bottom toolbar only once the terminal has answered a cursor
position request (CPR), and redraws only what changed, with cursor movements between:
the toolbar is never one run of text in the output. `Terminal` answers each request from
the cursor it keeps and replays the output onto a grid of characters, whose lines a test
reads as a user would see them (`toolbar()`, `text()`)."""

from __future__ import annotations

import re
import time

import pexpect

_CSI = re.compile(r"\x1b\[([?>=]?)([0-9;]*)([ -/]*)([@-~])")
_OSC = re.compile(r"\x1b\][^\x07\x1b]*(?:\x07|\x1b\\)")
_TOOLBAR = re.compile(r"(?:paused|Hz) \| cycle \d+")


class Terminal:
    """The screen of `child` (a pexpect child of `rows` x `cols`), kept up to date by
    `wait`; each CPR in the output is answered with the cursor's place."""

    def __init__(self, child: pexpect.spawn, rows: int = 40, cols: int = 120) -> None:
        self.child = child
        self.rows, self.cols = rows, cols
        self.grid = [[" "] * cols for _ in range(rows)]
        self.row = self.col = 0
        self.pending = ""  # an escape sequence cut between two reads
        self.output = ""  # everything read, escape sequences and all

    # --- what a test does -------------------------------------------------------------

    def send(self, text: str) -> None:
        self.child.send(text)

    def wait(self, ready, timeout: float = 20.0, what: str = "") -> None:
        """Read until `ready(self)` is true; fail with the screen after `timeout` s."""
        deadline = time.monotonic() + timeout
        while not ready(self):
            if time.monotonic() > deadline:
                raise AssertionError(f"waited {timeout} s for {what}; the screen:\n{self.text()}")
            self._read(0.1)

    def pause(self, seconds: float) -> None:
        """Keep the screen up to date (and answer requests) for `seconds`."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self._read(max(0.01, min(0.1, deadline - time.monotonic())))

    def toolbar(self) -> str:
        """The toolbar's line as shown, or '' while there is none."""
        for line in reversed(self.lines()):
            if _TOOLBAR.search(line):
                return line.strip()
        return ""

    def lines(self) -> list[str]:
        return ["".join(r).rstrip() for r in self.grid]

    def printed(self) -> str:
        """The screen without its toolbar: what was printed above the prompt."""
        return "\n".join(x for x in self.lines() if not _TOOLBAR.search(x)).rstrip()

    def text(self) -> str:
        return "\n".join(self.lines()).rstrip()

    # --- the terminal -------------------------------------------------------------------

    def _read(self, timeout: float) -> None:
        try:
            data = self.child.read_nonblocking(65536, timeout=timeout)
        except pexpect.TIMEOUT:
            return
        except pexpect.EOF:
            raise AssertionError(f"the REPL ended; the screen:\n{self.text()}") from None
        self.output += data
        self.feed(data)

    def feed(self, data: str) -> None:
        text, self.pending = self.pending + data, ""
        i = 0
        while i < len(text):
            c = text[i]
            if c == "\x1b":
                m = _CSI.match(text, i) or _OSC.match(text, i)
                if m is None:
                    if len(text) - i < 32:  # the rest arrives with the next read
                        self.pending = text[i:]
                        return
                    i += 1  # an escape we do not know: skip the ESC
                    continue
                if m.re is _CSI:
                    self._control(*m.groups())
                i = m.end()
                continue
            if c == "\r":
                self.col = 0
            elif c == "\n":
                self._down()
            elif c == "\b":
                self.col = max(0, self.col - 1)
            elif c >= " ":
                if self.col >= self.cols:  # at the margin (no autowrap while drawing)
                    self.col = self.cols - 1
                self.grid[self.row][self.col] = c
                self.col += 1
            i += 1

    def _down(self) -> None:
        if self.row == self.rows - 1:  # scroll
            self.grid = [*self.grid[1:], [" "] * self.cols]
        else:
            self.row += 1

    def _control(self, private: str, params: str, middle: str, final: str) -> None:
        if private or middle:  # modes (?25l, ?2004h ...), cursor shapes: nothing shown
            return
        args = [int(p) if p else 0 for p in params.split(";")] if params else []
        n = max(1, args[0]) if args else 1
        if final == "A":
            self.row = max(0, self.row - n)
        elif final == "B":
            self.row = min(self.rows - 1, self.row + n)
        elif final == "C":
            self.col = min(self.cols - 1, self.col + n)
        elif final == "D":
            self.col = max(0, self.col - n)
        elif final in "Hf":
            row, col = (args + [1, 1])[:2] if args else (1, 1)
            self.row, self.col = max(0, row - 1), max(0, col - 1)
        elif final == "J":
            mode = args[0] if args else 0
            if mode == 2:
                self.grid = [[" "] * self.cols for _ in range(self.rows)]
            elif mode == 0:
                self.grid[self.row][self.col :] = [" "] * (self.cols - self.col)
                for r in range(self.row + 1, self.rows):
                    self.grid[r] = [" "] * self.cols
        elif final == "K":
            self.grid[self.row][self.col :] = [" "] * (self.cols - self.col)
        elif final == "n" and args == [6]:  # where is the cursor?
            self.child.send(f"\x1b[{self.row + 1};{self.col + 1}R")
