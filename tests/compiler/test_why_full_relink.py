"""Why a redefinition relinked everything: the step function says whether the
incremental path made it and else why not, the runtime logs the reason at DEBUG under
the logger grl, and `grl show --then FILE --why-full-relink` prints it."""

from __future__ import annotations

import logging

from grl import Runtime
from grl.cli import main

PROGRAM = """
(define-input speed 0.5)
(define-signal a (+ speed 1.0))
(define-signal b (* a 2.0))
(define-output out b)
"""


def test_the_step_function_says_how_it_was_made(caplog):
    rt = Runtime()
    rt.eval(PROGRAM)
    rt.eval("(define-signal a (+ speed 2.0))")
    assert rt.step_function.incremental and rt.step_function.why_full_relink is None
    with caplog.at_level(logging.DEBUG, logger="grl"):
        rt.eval("(define-signal a (exact (round speed)))")  # a number still, but exact
    step = rt.step_function
    assert not step.incremental
    assert step.why_full_relink.startswith("what is known of a's value changed (")
    assert f"full relink: {step.why_full_relink}" in caplog.messages
    rt.step()
    assert rt.value("out") == 0.0


def test_grl_show_why_full_relink(tmp_path, capsys):
    base = tmp_path / "base.grl"
    base.write_text(PROGRAM)
    same = tmp_path / "same.grl"
    same.write_text("(define-signal a (+ speed 2.0))\n")
    many = tmp_path / "many.grl"
    many.write_text("".join(f"(define-signal x{i} (+ a {i}.0))\n" for i in range(20)))
    assert main(["show", str(base), "--then", str(same), "--why-full-relink"]) == 0
    assert capsys.readouterr().out == "incremental\n"
    assert main(["show", str(base), "--then", str(many), "--why-full-relink"]) == 0
    assert capsys.readouterr().out == "full relink: 20 definitions changed (more than 16)\n"
    assert main(["show", str(base), "--then", str(same)]) == 0
    assert "(s0 + 2.0)  # a  " in capsys.readouterr().out  # the redefined program's code
