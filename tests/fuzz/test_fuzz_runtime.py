"""The runtime fuzz suite (DESIGN.md, reliability): mutated examples through
`Runtime.eval` + `step`, through `grl check`, and as a redefinition of the running
example. Nothing but a GrlError may leave them (an `(exit)` counts as the program's
own request), nothing may hang, a failed cycle commits nothing and a rejected
redefinition leaves the running program as it was.

The cases are seeded (`--fuzz-seed`, default 12) and each runs in a process of its
own under a CPU limit and a wall-clock limit (fuzz_pool). `pytest --slow` runs the
long profile; docs/reliability.md records its figures. A failure lists each kind of
failure once, with a reproducer cut down to the forms that still fail.
"""

from __future__ import annotations

import time

import pytest
from fuzz_cases import FAILURES
from fuzz_reduce import make_cases, report_failures, summary


@pytest.mark.parametrize("mode", ["eval", "check", "redefine"])
def test_mutated_programs_raise_only_grl_errors_and_never_hang(mode, pool, profile, fuzz_seed):
    cases = make_cases(mode, profile, fuzz_seed)
    started = time.perf_counter()
    results = pool.run(cases)
    figures = summary(mode, results, time.perf_counter() - started)
    print(figures)
    failed = [r for r in results if r["status"] in FAILURES]
    if failed:
        pytest.fail(f"{figures}\n{report_failures(pool, cases, results)}", pytrace=False)
    # the suite reaches past the reader: most mutated programs are read, some link and run
    read = [r for r in results if "syntax error" not in r.get("error", {}).get("first_line", "")]
    assert len(read) > len(results) // 2, figures
    assert sum(r["status"] in ("ok", "run-error") for r in results) > len(results) // 20, figures
