"""What crosses from the control loop to the recording's writer (a batch, pickled), and
what the writer makes of it."""

from __future__ import annotations

import json
import pickle

from grl.observe.encode import plans_after, plans_body, plans_message
from grl.observe.sinks import pickled
from grl.observe.values import message_head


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


def test_the_writers_plans_message_is_the_live_servers():
    """The writer makes /grl/plans from the head it made for the cycle's values; a viewer
    gets plans_message's, and the file holds either one (tests/observe/test_observe_shared)."""
    body = plans_body([("patrol", True, True, 'patrol: at "a"'), ("go-to", False, False, "")])
    for cycle, t in [(0, 0.0), (12, 0.6000000000000001), (10**7, 1e6 / 3)]:
        made = plans_after(message_head(cycle, t), body.encode())
        assert made == plans_message(cycle, t, body)
        assert json.loads(made)["plans"][0]["state"] == 'patrol: at "a"'
