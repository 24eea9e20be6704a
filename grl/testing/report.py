"""What the runner prints for a result, and the JUnit XML that CI systems read.

PASS follows the corridor without touching a wall (60.0 s, 1201 cycles)
FAIL turns away when something appears ahead (3.0 s, 61 cycles)
  examples/wall-follow.test.grl:16:3: expectation 1 failed: (expect (within ...))
    decided at cycle 24 (1.2 s): it was never true from 1.0 s to 1.2 s
    base = (rt-vector 0.0 300.0)
"""

from __future__ import annotations

import os
from xml.etree import ElementTree as ET

from .run import Outcome, Result


def seconds(t: float) -> str:
    return f"{round(t, 6)!r} s"


def headline(r: Result) -> str:
    """The result's one line: PASS or FAIL, its name, how long it ran."""
    word = "PASS" if r.passed else "FAIL"
    if r.cycles == 0 and r.error is not None:
        return f"{word} {r.name}"
    seed = f", seed {r.seed}" if r.seed is not None else ""
    return f"{word} {r.name} ({seconds(r.seconds)}, {r.cycles} cycles{seed})"


def outcome_lines(o: Outcome) -> list[str]:
    lines = [
        f"{o.where}: expectation {o.index} failed: {o.text}",
        f"  decided at cycle {o.cycle} ({seconds(o.time)}): {o.why}",
    ]
    lines += [f"  {name} = {value}" for name, value in o.values]
    return lines


def details(r: Result) -> list[str]:
    """The lines under a FAIL: each failed expectation, or the error that stopped the
    run; the picture written of it."""
    lines: list[str] = []
    if r.error is not None:
        lines += r.error.splitlines()
    for o in r.failures:
        lines += outcome_lines(o)
    if r.plot:
        lines.append(r.plot)
    return lines


def text(r: Result) -> str:
    """The whole report of one result, as the runner prints it."""
    if r.passed:
        return headline(r)
    return "\n".join([headline(r), *(f"  {line}" for line in details(r))])


def tally(results: list[Result]) -> str:
    failed = sum(not r.passed for r in results)
    files = len({r.file for r in results})
    tests = "test" if len(results) == 1 else "tests"
    in_files = f"{files} file" + ("" if files == 1 else "s")
    return f"{len(results)} {tests} in {in_files}: {len(results) - failed} passed, {failed} failed"


def junit(results: list[Result]) -> bytes:
    """JUnit XML: a testsuite per test file, a testcase per define-test, a failure
    (an expectation that failed) or an error (a test or file that could not run) in it."""
    suites = ET.Element("testsuites", name="grl test")
    by_file: dict[str, list[Result]] = {}
    for r in results:
        by_file.setdefault(r.file, []).append(r)
    total = {"tests": 0, "failures": 0, "errors": 0, "time": 0.0}
    for file, rs in by_file.items():
        failures = sum(1 for r in rs if not r.passed and r.error is None)
        errors = sum(1 for r in rs if r.error is not None)
        spent = sum(r.wall for r in rs)
        suite = ET.SubElement(
            suites,
            "testsuite",
            name=file,
            tests=str(len(rs)),
            failures=str(failures),
            errors=str(errors),
            skipped="0",
            time=f"{spent:.3f}",
        )
        for key, n in (("tests", len(rs)), ("failures", failures), ("errors", errors)):
            total[key] += n
        total["time"] += spent
        for r in rs:
            case = ET.SubElement(
                suite,
                "testcase",
                classname=_classname(file),
                name=r.name,
                file=file,
                line=str(r.line),
                time=f"{r.wall:.3f}",
            )
            if r.passed:
                continue
            body = "\n".join([headline(r), *details(r)])
            if r.error is not None:
                first = r.error.splitlines()[0] if r.error else "error"
                ET.SubElement(case, "error", message=first, type="GrlError").text = body
            else:
                o = r.failures[0]
                message = f"{o.where}: expectation {o.index} failed: {o.text}: {o.why}"
                ET.SubElement(case, "failure", message=message, type="expectation").text = body
            if r.summary:
                ET.SubElement(case, "system-out").text = "\n".join(r.summary)
    for key in ("tests", "failures", "errors"):
        suites.set(key, str(total[key]))
    suites.set("time", f"{total['time']:.3f}")
    ET.indent(suites)
    return ET.tostring(suites, encoding="utf-8", xml_declaration=True) + b"\n"


def _classname(file: str) -> str:
    """A test file's path as JUnit's dotted class name (examples.wall-follow.test)."""
    stem = file.removesuffix(".grl")
    return ".".join(p for p in stem.replace(os.sep, "/").split("/") if p not in ("", ".", ".."))
