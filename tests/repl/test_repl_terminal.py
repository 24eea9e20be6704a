"""`grl repl` in a real pseudo-terminal (pexpect), typed as a user would."""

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
    # the control loop takes the new action from its next cycle: ask until base says so
    for _ in range(100):  # bounded: each answer comes within the child's timeout
        child.send("base\r")
        if child.expect([r"= \(rt-vector 0\.25 0\.0\)", r"= \(rt-vector [^)]*\)"]) == 0:
            break
    else:
        raise AssertionError(f"base never became (rt-vector 0.25 0.0): {child.after!r}")


def test_completion_of_a_user_defined_name(repl):
    child = repl()
    child.send("(define (my-long-name) (* 1111 7))\r")
    child.expect("grl>")  # defined: the completer knows the name
    child.send("(my-lo\t")
    child.expect("ng-name")  # the completion, typed in
    child.send(")\r")  # "(my-lo)" would be an unbound variable: 7777 needs the completion
    child.expect("7777")


def test_ctrl_c_interrupts_an_endless_loop(repl):
    child = repl()
    child.send("(begin (display (* 1111 3)) (flush-output-port) (let loop () (loop)))\r")
    child.expect("3333")  # the loop is running (the typed line does not say 3333)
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
