"""Fixtures of the bridge tests: `grl` subprocesses and Zenoh test peers, always cleaned up."""

from __future__ import annotations

import pytest
from bridge_helpers import Grl, Peer, open_peer


@pytest.fixture
def grl():
    """Start `grl` subprocesses: grl("bridge", ...); all are killed at the end."""
    started: list[Grl] = []

    def start(*args: str) -> Grl:
        g = Grl(*args)
        started.append(g)
        return g

    yield start
    for g in started:
        g.kill()


@pytest.fixture
def peer():
    """Peer(listen=...) or Peer(connect=...); closed at the end."""
    made: list[Peer] = []

    def make(listen: str | None = None, connect: str | None = None) -> Peer:
        p = Peer(open_peer(listen, connect))
        made.append(p)
        return p

    yield make
    for p in made:
        p.close()
