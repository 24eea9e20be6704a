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


# DDS (tests/bridge/test_dds_*.py): every participant on tests/conftest.py's loopback
# configuration, on a domain of the test's own, closed at the end of the test
@pytest.fixture
def domain() -> int:
    """A DDS domain of this test's own, so that DDS tests run at once do not meet."""
    from dds_peers import random_domain

    return random_domain()


@pytest.fixture
def open_dds(domain):
    """open_dds(**options): a dds Transport on the test's domain, closed at the end."""
    from grl.bridge import dds

    made = []

    def make(**options):
        options.setdefault("distro", "jazzy")  # not the ROS_DISTRO of whoever runs the tests
        t = dds.open_transport(domain=domain, **options)
        made.append(t)
        return t

    yield make
    for t in made:
        t.close()


@pytest.fixture
def dds_peer(domain):
    """dds_peer(): a plain cyclonedds participant on the test's domain, closed at the end."""
    from dds_peers import DdsPeer

    made = []

    def make():
        p = DdsPeer(domain)
        made.append(p)
        return p

    yield make
    for p in made:
        p.close()
