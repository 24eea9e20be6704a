"""The prompt through prompt_toolkit's pipe input: what a user types, line by line."""

import pytest
from prompt_toolkit.document import Document
from prompt_toolkit.input import create_pipe_input
from prompt_toolkit.output import DummyOutput

from grl.interactive import Session
from grl_repl.app import NameCompleter, history_path, interact, prompt_session


@pytest.fixture(autouse=True)
def data_home(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path))
    return tmp_path


def typed(keys: str, file: str | None = None) -> list[str]:
    """What the REPL writes when a user types `keys` (then Ctrl-D)."""
    out: list[str] = []
    session = Session(file, write=out.append, run=False)
    try:
        with create_pipe_input() as inp:
            inp.send_text(keys + "\x04")
            interact(session, prompt_session(session, input=inp, output=DummyOutput()), patch=False)
    finally:
        session.close()
    return out


def test_one_form_per_line():
    assert typed("(+ 1 2)\r(* 6 7)\r") == ["3", "42"]


def test_a_multi_line_definition_is_read_until_balanced():
    assert typed("(define (double x)\r  (* x 2))\r(double 21)\r") == ["42"]


def test_a_pasted_block_of_several_forms():
    assert typed("(define a 1) (define b 2)\r(+ a\r b)\r") == ["3"]


def test_an_error_and_the_session_continues():
    out = typed("(car '())\r(+ 1 1)\r")
    assert "car: expected a pair" in out[0] and out[-1] == "2"


def test_quit_ends_the_session():
    assert typed(",quit\r(+ 1 2)\r") == []


def test_history_is_kept_in_the_data_directory(data_home):
    typed("(define (f)\r 1)\r")
    path = history_path()
    assert str(path).startswith(str(data_home))
    assert "(define (f)" in path.read_text()


def test_completion_of_a_user_defined_name():
    session = Session(write=lambda _: None, run=False)
    try:
        session.handle("(define (my-long-name) 1)")
        got = [c.text for c in NameCompleter(session).get_completions(Document("(my-lo"), None)]
        assert got == ["my-long-name"]
        got = [c.text for c in NameCompleter(session).get_completions(Document(",pla"), None)]
        assert got == ["plans"]
    finally:
        session.close()
