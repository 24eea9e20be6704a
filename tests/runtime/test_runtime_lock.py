"""Runtime.lock: a cycle on one thread never interleaves with a transaction on another."""

import threading

from grl import Runtime


def test_a_step_waits_for_the_lock_holder():
    rt = Runtime()
    rt.eval("(define-signal c cycle)")
    done = threading.Event()

    def step():
        rt.step()
        done.set()

    with rt.lock:
        t = threading.Thread(target=step)
        t.start()
        assert not done.wait(0.2)  # blocked while this thread holds the lock
        assert rt.cycle == 0
        rt.eval("(define-signal c (* 10 cycle))")  # reentrant: eval inside the lock
    t.join(5)
    assert done.is_set() and rt.value("c") == 0
    rt.step()
    assert rt.value("c") == 10
