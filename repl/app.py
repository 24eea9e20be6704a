"""The prompt: prompt_toolkit reading complete forms, with highlighting, history,
suggestions, completion and a toolbar, while the control loop runs behind it. The session
and its meta-commands are grl's own (grl/interactive), shared with the Jupyter kernel."""

from __future__ import annotations

import contextlib
import os
import re
import sys
from collections.abc import Iterable
from pathlib import Path

from prompt_toolkit import PromptSession
from prompt_toolkit.auto_suggest import AutoSuggestFromHistory
from prompt_toolkit.completion import Completer, Completion
from prompt_toolkit.history import FileHistory, History, InMemoryHistory
from prompt_toolkit.key_binding import KeyBindings
from prompt_toolkit.lexers import PygmentsLexer
from prompt_toolkit.patch_stdout import patch_stdout
from pygments.lexers.lisp import SchemeLexer

from grl.interactive import COMMANDS, Quit, Session

# the characters of a Scheme identifier (a word to complete)
_WORD = re.compile(r"[^\s()\[\]'`,\";#]+$")


def history_path() -> Path:
    """$XDG_DATA_HOME/grl/repl-history (~/.local/share/grl/repl-history by default)."""
    base = os.environ.get("XDG_DATA_HOME") or os.path.join(
        os.path.expanduser("~"), ".local", "share"
    )
    return Path(base) / "grl" / "repl-history"


class NameCompleter(Completer):
    """Global names and signal names; meta-commands after a leading comma."""

    def __init__(self, session: Session) -> None:
        self.session = session

    def get_completions(self, document, complete_event):
        before = document.text_before_cursor
        if before.lstrip().startswith(",") and " " not in before.strip():
            word = before.strip()[1:]
            for name in COMMANDS:
                if name.startswith(word):
                    yield Completion(name, -len(word))
            return
        m = _WORD.search(before)
        if not m:
            return
        word = m.group(0)
        for name in self.session.completions():
            if name.startswith(word):
                yield Completion(name, -len(word))


def _bindings(session: Session) -> KeyBindings:
    kb = KeyBindings()

    @kb.add("enter")
    @kb.add("c-j")
    def _(event) -> None:
        buf = event.current_buffer
        if session.is_complete(buf.text):
            buf.validate_and_handle()
        else:
            buf.insert_text("\n")

    return kb


def prompt_session(session: Session, history: History | None = None, **kwargs) -> PromptSession:
    """The prompt_toolkit side of `session` (kwargs: input=, output= for tests)."""
    if history is None:
        path = history_path()
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            history = FileHistory(str(path))
        except OSError:
            history = InMemoryHistory()
    return PromptSession(
        "grl> ",
        multiline=True,
        prompt_continuation="... ",
        key_bindings=_bindings(session),
        lexer=PygmentsLexer(SchemeLexer),
        history=history,
        auto_suggest=AutoSuggestFromHistory(),
        completer=NameCompleter(session),
        complete_while_typing=False,
        bottom_toolbar=session.toolbar,
        refresh_interval=0.5,
        **kwargs,
    )


def interact(session: Session, prompt: PromptSession, patch: bool = True) -> int:
    """Read and evaluate until Ctrl-D, ,quit or (exit); Ctrl-C interrupts an evaluation.

    With `patch`, whatever any thread prints while the prompt is shown appears above it.
    Returns the exit status ((exit N) gives N)."""
    while True:
        try:
            # patched for the prompt only: what an evaluation prints is on the terminal
            # before the next prompt is drawn (a proxy kept across evaluations writes it
            # from its own thread, which could come after that prompt and over it)
            with patch_stdout(raw=True) if patch else contextlib.nullcontext():
                text = prompt.prompt()
        except KeyboardInterrupt:  # Ctrl-C at the prompt: drop the line
            continue
        except EOFError:
            return 0
        try:
            session.handle(text)
        except Quit as q:
            return q.status
        except KeyboardInterrupt:
            session.write("interrupted")


def run_script(session: Session, lines: Iterable[str]) -> int:
    """Evaluate forms read from `lines` (standard input that is not a terminal), as
    the prompt would, with no terminal UI: results and errors on standard output.

    Returns (exit N)'s N, else 1 if any input or cycle failed, else 0."""
    text = ""
    for line in lines:
        text += line
        if not session.is_complete(text):
            continue
        try:
            session.handle(text)
        except Quit as q:
            return q.status
        text = ""
    if text.strip():  # the input ended inside a form: let the reader say where
        session.handle(text)
    return 1 if session.errors else 0


def main(
    file: str | None = None,
    world: str | None = None,
    hz: float = 20.0,
    foxglove: tuple[str, int] | None = None,
    robot: dict | None = None,
    record: str = "",
    history: float = 60.0,
    backend: str = "python",
) -> int:
    if file and not os.path.isfile(file):
        print(f"error: cannot read {file}: no such file", file=sys.stderr)
        return 1
    with terminated():
        scripted = not sys.stdin.isatty()  # then the loop waits for ,run or ,step
        session = Session(
            file,
            world,
            hz,
            run=not scripted,
            foxglove=foxglove,
            robot=robot,
            record=record,
            history=history,
            backend=backend,
        )
        if scripted:
            try:
                return run_script(session, sys.stdin)
            finally:
                session.close()
        try:
            session.write("GRL REPL: ,help for commands, Ctrl-D to leave")
            return interact(session, prompt_session(session))
        finally:
            session.close()


@contextlib.contextmanager
def terminated():
    """SIGTERM ends the session as Ctrl-D does, through its close (the robot's zero
    command, the recording finished), with the status 143 of a terminated process."""
    import signal

    def handler(signum, frame) -> None:
        raise SystemExit(128 + signum)

    old = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)
