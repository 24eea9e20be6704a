"""Options of the whole test suite."""

from __future__ import annotations


def pytest_addoption(parser):
    group = parser.getgroup("grl")
    group.addoption(
        "--slow",
        action="store_true",
        default=False,
        help="run the long profiles (the fuzz suite's: about 60,000 cases)",
    )
    group.addoption(
        "--fuzz-seed",
        default="12",
        help="seed of the fuzz suite's cases (default 12; the same seed gives the same cases)",
    )
    group.addoption(
        "--fuzz-jobs",
        type=int,
        default=None,
        help="processes the fuzz suite runs cases in (default: 2, or 1 on one core)",
    )
