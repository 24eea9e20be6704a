"""The pytest plugin (the `pytest11` entry point `grl`): `pytest` collects `*.test.grl`
and `test_*.grl` files, each `define-test` one item named after it, reported as `grl test`
reports it; and the fixtures `grl_runtime` (a fresh Runtime) and `grl_sim` (run a program
as a test would: grl/testing/python.py).

Loaded into every pytest session of an environment where grl is installed, so it costs
nothing until it is used: this module imports only pytest; grl is imported when a test
file is collected or a fixture is asked for. `--grl-seed N`, `--grl-plots DIR` and
`--grl-backend c` are `grl test`'s `--seed`, `--plots` and `--backend`.
"""

from __future__ import annotations

import pytest

from grl.testing.names import is_test_file


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("grl", "grl behavior tests (*.test.grl)")
    group.addoption(
        "--grl-seed",
        type=int,
        default=0,
        metavar="N",
        help="the noise seed of every grl test that names none (default 0)",
    )
    group.addoption(
        "--grl-backend",
        choices=["python", "c"],
        default="python",
        help="run every grl test on this back end (c: the native step function, docs/c-backend.md)",
    )
    group.addoption(
        "--grl-plots",
        default="",
        metavar="DIR",
        help="write the picture of each failing grl test's run into DIR",
    )


def pytest_collect_file(file_path, parent):
    if is_test_file(file_path.name):
        return GrlFile.from_parent(parent, path=file_path)
    return None


class GrlFailure(Exception):
    """A grl test that failed: its report is the runner's text, not a traceback."""


class GrlFile(pytest.File):
    """A test file: one item per define-test."""

    def collect(self):
        from grl.errors import GrlError
        from grl.testing.forms import read_test_file

        try:
            test_file = read_test_file(str(self.path))
        except GrlError as e:
            raise self.CollectError(e.format()) from None
        for test in test_file.tests:
            yield GrlItem.from_parent(self, name=test.name, test_file=test_file, spec=test)


class GrlItem(pytest.Item):
    """One define-test."""

    def __init__(self, *, test_file, spec, **kwargs) -> None:
        super().__init__(**kwargs)
        self.test_file = test_file
        self.spec = spec

    def runtest(self) -> None:
        from grl.testing.report import details
        from grl.testing.run import Options, run_test

        config = self.config
        options = Options(
            seed=config.getoption("grl_seed"),
            plots=config.getoption("grl_plots") or None,
            keep_trace=False,
            backend=config.getoption("grl_backend"),
        )
        result = run_test(self.test_file, self.spec, options)
        self.add_report_section("call", "grl", "\n".join(result.summary))
        if not result.passed:
            raise GrlFailure("\n".join(details(result)))

    def repr_failure(self, excinfo, style=None):
        if isinstance(excinfo.value, GrlFailure):
            return str(excinfo.value)
        return super().repr_failure(excinfo, style)

    def reportinfo(self):
        return self.path, self.spec.span.line - 1, f"grl test: {self.name}"


@pytest.fixture
def grl_runtime():
    """A fresh grl Runtime (dt 0.01 s, as Runtime() makes it)."""
    from grl import Runtime

    return Runtime()


@pytest.fixture
def grl_sim():
    """`grl_sim(program, world=..., seconds=..., ...)`: the Run of a program as a test
    runs it, with `.summary`, `.trace`, `.frame()` and the expectations `.always(...)`,
    `.never`, `.eventually`, `.at_least`, `.at_most`, `.expect(...)`."""
    from grl.testing.python import simulate

    return simulate
