"""Fixtures of the fuzz suite: the profile (`--slow`), the seed and the worker pool."""

from __future__ import annotations

import os

import pytest
from fuzz_pool import Pool
from fuzz_reduce import PROFILES


@pytest.fixture(scope="session")
def profile(request):
    return PROFILES["slow" if request.config.getoption("--slow") else "ci"]


@pytest.fixture(scope="session")
def fuzz_seed(request) -> str:
    return str(request.config.getoption("--fuzz-seed"))


@pytest.fixture(scope="session")
def pool(request):
    jobs = request.config.getoption("--fuzz-jobs") or min(2, os.cpu_count() or 1)
    p = Pool(jobs)
    yield p
    p.close()
