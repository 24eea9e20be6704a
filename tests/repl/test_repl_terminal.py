"""`grl repl` in a real pseudo-terminal (pexpect), typed as a user would."""

import time

import pexpect  # the test extra installs it: these tests must run, not skip


def test_a_multi_line_definition(repl):
    child = repl()
    child.send("(define (double x)\r")
    child.expect(r"\.\.\.")
    child.send("  (* x 1111))\r")
    child.send("(double 3)\r")
    child.expect("3333")


def test_an_error_and_the_session_continues(repl):
    child = repl()
    child.send("(car 1)\r")
    child.expect("expected a pair")
    child.send("(* 1234 2)\r")
    child.expect("2468")


def test_a_running_plan_picks_up_a_redefined_action(repl):
    child = repl("examples/patrol.grl", "--sim", "arena")
    child.send(",plans\r")
    child.expect(r"patrol\s+plan\s+running")
    child.send(
        "(define-action (go-to (x 0.0) (y 0.0))\r  (terminate-when #f)\r  (rt-vector 0.25 0.0))\r"
    )
    child.expect("redefined go-to")
    time.sleep(0.5)  # a few cycles at 20 Hz
    child.send("base\r")
    child.expect(r"= \(rt-vector 0\.25 0\.0\)")


def test_completion_of_a_user_defined_name(repl):
    child = repl()
    child.send("(define (my-long-name) (* 1111 7))\r")
    child.send("(my-lo\t")
    time.sleep(0.3)
    child.send(")\r")  # "(my-lo)" would be an unbound variable: 7777 needs the completion
    child.expect("7777")


def test_ctrl_c_interrupts_an_endless_loop(repl):
    child = repl()
    child.send("(let loop () (loop))\r")
    time.sleep(0.5)
    child.sendintr()
    child.expect("interrupted")
    child.send("(* 1234 2)\r")
    child.expect("2468")


def test_ctrl_d_exits_cleanly(repl):
    child = repl("--hz", "50")
    child.sendeof()
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 0
