"""Finding test files and running their tests, in this process or in several.

A run's results come in the order the tests were found, whatever the number of worker
processes: each test is one job (its file and its index in the file), and a worker reads
the file itself, so a test's run is the same in a worker as here (determinism).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass

from grl.errors import GrlError

from .forms import TestFile, read_test_file
from .names import is_test_file
from .run import Options, Result, run_test

SKIPPED_FOLDERS = ("__pycache__", "node_modules")


def find_files(paths: list[str]) -> list[str]:
    """The test files under `paths` (a file named is taken as it is; a folder is searched
    for `*.test.grl` and `test_*.grl`, skipping hidden folders), sorted per path. A path
    that does not exist is a GrlError."""
    found: list[str] = []
    for path in paths:
        if os.path.isfile(path):
            found.append(path)
        elif os.path.isdir(path):
            for folder, subfolders, files in os.walk(path):
                subfolders[:] = sorted(
                    d for d in subfolders if not d.startswith(".") and d not in SKIPPED_FOLDERS
                )
                found += [os.path.join(folder, f) for f in sorted(files) if is_test_file(f)]
        else:
            raise GrlError(f"no such file or folder: {path}")
    return list(dict.fromkeys(os.path.normpath(p) for p in found))


@dataclass
class Job:
    """One test to run: its file and its index there."""

    path: str
    index: int
    name: str


def load_failure(path: str, error: GrlError) -> Result:
    """The result of a test file that does not load: a failed test named after it."""
    line = error.span.line if error.span is not None else 1
    result = Result(f"{path} (the test file did not load)", path, line, False)
    result.error = error.format()
    return result


def plan(files: list[str], keyword: str = "") -> tuple[list[Job], list[Result]]:
    """The jobs of the tests whose names hold `keyword` (ignoring case), and a failed
    result for each file that does not read."""
    jobs, broken = [], []
    for path in files:
        try:
            test_file = read_test_file(path)
        except GrlError as e:
            broken.append(load_failure(path, e))
            continue
        for i, test in enumerate(test_file.tests):
            if keyword.lower() in test.name.lower():
                jobs.append(Job(path, i, test.name))
    return jobs, broken


_files: dict[str, TestFile] = {}  # a run reads each file once (a worker: once per worker)


def run_job(job: Job, options: Options) -> Result:
    """Run one job (in this process or a worker's)."""
    test_file = _files.get(job.path)
    if test_file is None:
        test_file = _files[job.path] = read_test_file(job.path)
    return run_test(test_file, test_file.tests[job.index], options)


def run_jobs(
    jobs: list[Job],
    options: Options,
    workers: int = 1,
    stop_at_failure: bool = False,
    each: Callable[[Result], None] | None = None,
) -> list[Result]:
    """Run `jobs` in order (in `workers` processes when more than 1), calling `each` with
    every result as it is known, in order; `stop_at_failure` stops after the first
    failure (later results are not reported even if a worker had them)."""
    _files.clear()  # read afresh: a file may have changed since an earlier run here
    results = []
    for result in _results(jobs, options, workers):
        results.append(result)
        if each is not None:
            each(result)
        if stop_at_failure and not result.passed:
            break
    return results


def _results(jobs: list[Job], options: Options, workers: int) -> Iterator[Result]:
    if workers <= 1 or len(jobs) <= 1:
        for job in jobs:
            yield run_job(job, options)
        return
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=min(workers, len(jobs))) as pool:
        futures = [pool.submit(run_job, job, options) for job in jobs]
        try:
            for future in futures:
                yield future.result()
        finally:
            for future in futures:
                future.cancel()
