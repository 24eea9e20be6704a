"""One session and one meta-command table for the REPL and the kernel (grl/interactive):
what a command does is written once; a front end renders its text and rich output."""

from __future__ import annotations

import re
import tempfile

import pytest

from grl import GrlError
from grl.interactive import COMMANDS, Command, Session, add, remove
from grl.kernel.frontend import CellFrontend, cell_session


def said(s: Session, text: str) -> str:
    del s.out[:]
    s.handle(text)
    return "\n".join(s.out)


def test_an_unknown_command_is_an_error_that_suggests_the_closest(session):
    errors = session.errors
    assert said(session, ",stpe 3") == (
        "error: unknown command ,stpe: did you mean ,stop or ,step? (,help lists them)"
    )
    assert session.errors == errors + 1
    assert isinstance(session.last_error, GrlError)
    assert said(session, ",frobnicate") == "error: unknown command ,frobnicate (,help lists them)"


def test_a_prefix_names_the_one_command_it_starts(session):
    assert said(session, ",sta") == said(session, ",stats")
    text = said(session, ",s")
    assert text.startswith("error: ambiguous command ,s: ")
    assert ",step" in text and ",stats" in text and ",sim" in text


def test_help_lists_every_command_of_the_one_table(session):
    text = said(session, ",help")
    assert "an input's forms are one transaction" in text
    for name in COMMANDS:
        assert re.search(rf"^  ,{name}\b", text, re.M), name


def test_a_command_added_once_works_in_the_repl_and_in_a_cell():
    def ticks(s: Session, args: list[str]) -> None:
        n = int(args[0]) if args else 1
        s.run_cycles(n)
        s.write(f"cycle {s.rt.cycle}")
        s.display({"text/plain": f"{n} ticks", "text/html": f"<b>{n} ticks</b>"})

    add(Command("ticks", "ticks [N]  run N cycles and show a table", ticks))
    try:
        out: list[str] = []
        repl = Session(write=out.append, run=False)
        try:
            repl.handle(",ticks 3")
            assert out == ["cycle 3", "3 ticks"]  # the REPL writes the rich output's text
        finally:
            repl.close()
        lines: list[str] = []
        shown: list[dict[str, str]] = []
        frontend = CellFrontend(lines.append, lines.append, shown.append)
        cell = cell_session(frontend)
        try:
            cell.loop.pause()
            outcome = frontend.begin_cell()
            cell.handle(",ticks 2")
            frontend.end_cell()
            assert outcome.errors == []
            assert lines[-1].startswith("cycle ")
            assert shown == [{"text/plain": "2 ticks", "text/html": "<b>2 ticks</b>"}]
        finally:
            cell.close()
    finally:
        remove("ticks")
    assert "ticks" not in COMMANDS


def test_a_cells_error_belongs_to_its_reply():
    lines: list[str] = []
    frontend = CellFrontend(lines.append, lines.append, lambda data: None)
    s = cell_session(frontend)
    try:
        outcome = frontend.begin_cell()
        s.handle(",nosuch")
        s.handle("(define-signal a (+ 1 #t))")
        frontend.end_cell()
        assert [e.sentence() for e in outcome.errors][0] == (
            "unknown command ,nosuch (,help lists them)"
        )
        assert len(outcome.errors) == 2
        assert lines == []  # not written to the stream: the reply carries them
    finally:
        s.close()


def test_a_table_of_the_next_cycles_is_text_at_the_repl(session):
    session.handle("(define-signal y (* 2 cycle))")
    text = said(session, ",trace y 3")
    rows = [line.split() for line in text.splitlines()]
    assert rows[0] == ["cycle", "time", "y"]
    assert [(int(c), float(t), int(y)) for c, t, y in rows[1:]] == [
        (0, 0.0, 0),
        (1, 0.05, 2),
        (2, 0.1, 4),
    ]


def test_a_picture_at_the_repl_is_saved_and_its_file_named(session, tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    session.handle("(define-signal y (* 2 cycle))")
    said(session, ",trace y 5")
    text = said(session, ",plot y")
    m = re.fullmatch(r"<picture: traced signals; y>: saved to (.+\.png)", text)
    assert m, text
    data = open(m.group(1), "rb").read()
    assert data.startswith(b"\x89PNG")
    assert m.group(1).startswith(str(tmp_path))
    assert said(session, ",plot nothing").startswith("error: no values of nothing to plot")


def test_sim_drives_the_robot_at_the_repl_too(session):
    text = said(session, ",sim arena")
    assert "running without the simulator until the program defines the output base" in text
    session.handle("(define-output base (rt-vector 0.0 100.0))")
    assert "the simulated robot in arena is driven by base now" in session.out
    x0 = session.sim.robot.x
    session.handle(",step 10")
    assert session.sim.robot.x != x0


def test_stop_ends_a_running_plan(session):
    session.handle("(define-register r 0)\n(define-plan (count) (while #t (set! r (+ r 1))))")
    session.handle("(start (count))")
    said(session, ",step 2")
    assert "running" in said(session, ",plans")
    assert said(session, ",stop count") == "stopped count"
    said(session, ",step")
    assert "idle" in said(session, ",plans")


def test_stats_says_how_the_last_definition_was_linked(session):
    session.handle("(define-input n 0)\n(define-signal a (+ n 1))\n(define-signal b (+ a 1))")
    session.handle("(define-signal a (+ n 2))")
    assert "last relink: incremental" in said(session, ",stats")
    session.handle("(define-input s 0.0)")
    session.handle("(define-signal s 1.0)")
    line = [x for x in said(session, ",stats").splitlines() if x.startswith("last relink")]
    assert line == [
        f"last relink: full (generation {session.rt.generation}): "
        f"{session.rt.step_function.why_full_relink}"
    ]
    assert line[0].endswith(": s changed its role")


def test_the_kernels_history_of_traced_values_is_the_sessions(session):
    session.handle("(define-signal y (* 3 cycle))")
    session.handle(",trace y")
    session.handle(",step 4")
    assert [row["y"] for _, row in session.values] == [0, 3, 6, 9]
