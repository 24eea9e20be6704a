"""`session`: a Session without a terminal or a running loop. (`repl`, the REPL in a
real pseudo-terminal, is in tests/conftest.py: the bridge tests use it too.)"""

import pytest

from grl.interactive import Session


@pytest.fixture
def session():
    """A session with no loop running; what it writes is kept in `session.out`."""
    out: list[str] = []
    s = Session(write=out.append, run=False)
    s.out = out
    yield s
    s.close()
