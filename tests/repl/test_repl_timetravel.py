"""The debugger at a real prompt (issue 26): a breakpoint fires while the loop runs in
real time, the toolbar shows it, and ,why, ,at, ,rewind and ,whatif answer; typed into
`grl repl` in a pseudo-terminal that answers prompt_toolkit as a terminal does."""

from __future__ import annotations

import re

import pytest
from repl_screen import Terminal

pytestmark = pytest.mark.slow


def test_break_why_rewind_whatif_at_a_real_prompt(repl):
    term = Terminal(repl("examples/wander.grl", "--sim", "cluttered", cpr=True))
    term.wait(lambda t: re.search(r"Hz \| cycle [1-9]", t.toolbar()), what="running")
    term.send(",break blocked?\r")
    term.wait(
        lambda t: "paused" in t.toolbar() and "break 1: blocked?" in t.toolbar(), what="the break"
    )
    screen = term.text()
    cycle = int(re.search(r"break 1: blocked\? at cycle (\d+)", screen).group(1))
    term.send(",why base\r")
    term.wait(
        lambda t: (
            "avoid won: the first active of (escape avoid wander)" in t.text()
            or "escape won:" in t.text()
        ),
        what="why",
    )
    term.send(f",at {cycle} blocked?\r")
    term.wait(lambda t: f"blocked? at cycle {cycle} = #t" in t.text(), what="at")
    term.send(",rewind 5\r")
    term.wait(lambda t: f"rewound to cycle {cycle - 4}, paused" in t.text(), what="rewind")
    term.send("(define-signal avoid (behavior blocked? (rt-vector away 0.0)))\r")
    term.wait(lambda t: "redefined avoid" in t.text(), what="redefined")
    term.send(",whatif\r")
    term.wait(lambda t: "open-loop on the recorded inputs" in t.text(), what="whatif")
