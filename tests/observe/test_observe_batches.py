"""What crosses from the control loop to the recording's writer: a batch, pickled."""

from __future__ import annotations

import pickle

from grl.observe.sinks import pickled


def test_a_batch_comes_back_as_it_was_sent():
    record = (0, 50_000_000, 1, 0.05, (1.5, (0.0, 400.0), (True, "patrol: moving")), None)
    shared = (0, 100_000_000, 2, 0.1, (1.5,), None, (b'{"cycle":2}', None))
    batch = [("values", [3, 4], 5), record, shared, (7, 50_000_000, (0.05, 1.0, 2.0, 0.5))]
    assert pickle.loads(pickled(batch)) == batch


def test_a_payload_that_refers_to_itself_is_sent_too():
    ring: list = [1.0]
    ring.append(ring)
    back = pickle.loads(pickled([(7, 0, (0.0, ring))]))
    (_, _, (_, got)) = back[0]
    assert got[0] == 1.0 and got[1] is got
