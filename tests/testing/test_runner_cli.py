"""`grl test` as a user runs it (issue 27): one line per test, a failure's expectation with
its file:line:col, the cycle and time that decided it and the values it read; exit 0, 1
or 2; -k, -x; a test file that does not load; JUnit XML; the simulator fixture and its
determinism; scripted inputs, ramps and recordings; redefinitions and plans started by a
test; -j giving the serial run's results."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest
from testing_helpers import TESTS, WALL

from grl.cli import main
from grl.testing import Options, read_test_file, run_test


def grl_test(capsys, *args: str) -> tuple[int, str, str]:
    status = main(["test", *args])
    out = capsys.readouterr()
    return status, out.out, out.err


def test_a_pass_and_a_failure_as_the_runner_prints_them(tmp_path, capsys, monkeypatch):
    (tmp_path / "wall.test.grl").write_text(TESTS)
    monkeypatch.chdir(tmp_path)
    status, out, _ = grl_test(capsys)
    assert status == 1
    assert out.splitlines() == [
        "PASS turns away when something appears ahead (3.0 s, 61 cycles)",
        "FAIL keeps its speed (3.0 s, 61 cycles)",
        "  wall.test.grl:15:3: expectation 2 failed: "
        "(expect (always (> (rt-vector-translation base) 200)))",
        "    decided at cycle 20 (1.0 s): it was false at 1.0 s",
        "    base = (rt-vector 1.2 150.0)",
        "2 tests in 1 file: 1 passed, 1 failed",
    ]


def test_k_selects_by_name_and_x_stops_at_the_first_failure(tmp_path, capsys):
    path = tmp_path / "wall.test.grl"
    path.write_text(TESTS + TESTS.split(f'(load "{WALL}")')[1].replace('test "', 'test "again '))
    status, out, _ = grl_test(capsys, str(path), "-k", "TURNS")
    assert status == 0
    assert out.splitlines()[-1] == "2 tests in 1 file: 2 passed, 0 failed"
    status, out, _ = grl_test(capsys, str(path), "-x")
    assert status == 1
    assert [line.split(" (")[0] for line in out.splitlines() if line[:4] in ("PASS", "FAIL")] == [
        "PASS turns away when something appears ahead",
        "FAIL keeps its speed",
    ]


def test_usage_errors_exit_2(tmp_path, capsys):
    assert grl_test(capsys, str(tmp_path / "nowhere"))[0:3:2] == (
        2,
        f"error: no such file or folder: {tmp_path / 'nowhere'}\n",
    )
    status, _, err = grl_test(capsys, str(tmp_path))
    assert (status, err) == (
        2,
        f"error: no test files in {tmp_path} (test files are *.test.grl and test_*.grl)\n",
    )
    (tmp_path / "test_wall.grl").write_text("(define-signal x 1)\n")
    status, _, err = grl_test(capsys, str(tmp_path))
    assert (status, err) == (2, f"error: no define-test in {tmp_path / 'test_wall.grl'}\n")
    (tmp_path / "test_wall.grl").write_text(TESTS)
    status, _, err = grl_test(capsys, str(tmp_path), "-k", "nothing like it")
    assert (status, err) == (2, "error: no test's name holds 'nothing like it'\n")
    status, _, err = grl_test(capsys, str(tmp_path), "--plots", str(tmp_path / "a" / "b"))
    assert (status, err) == (
        2,
        f"error: cannot write {tmp_path / 'a' / 'b'}: no folder {tmp_path / 'a'}\n",
    )
    status, _, err = grl_test(capsys, str(tmp_path), "--plots", str(tmp_path / "test_wall.grl"))
    assert (status, err) == (2, f"error: --plots {tmp_path / 'test_wall.grl'}: not a folder\n")
    with pytest.raises(SystemExit) as stop:
        main(["test", "-j", "0"])
    assert stop.value.code == 2


def test_a_test_file_that_does_not_load_is_a_located_failure(tmp_path, capsys):
    (tmp_path / "a.test.grl").write_text('\n(define-test "x"\n  (seconds 1)\n  (expect #t)\n')
    (tmp_path / "b.test.grl").write_text(
        f'\n(load "{WALL}")\n(define-test "y"\n  (seconds 1)\n  (expect (> nothing 1)))\n'
    )
    status, out, _ = grl_test(capsys, str(tmp_path))
    assert status == 1
    a, b = str(tmp_path / "a.test.grl"), str(tmp_path / "b.test.grl")
    assert f"FAIL {a} (the test file did not load)\n  {a}:2:1: syntax error:" in out
    assert f"FAIL y\n  {b}:5:14: error: unbound variable: nothing" in out
    assert out.splitlines()[-1] == "2 tests in 2 files: 0 passed, 2 failed"


def test_a_program_that_does_not_load_is_located_in_the_program(tmp_path, capsys):
    (tmp_path / "bad.grl").write_text("\n(define-signal x (+ 1 nowhere))\n")
    (tmp_path / "bad.test.grl").write_text(
        '(load "bad.grl")\n(define-test "z"\n  (cycles 1)\n  (expect #t))\n'
    )
    status, out, _ = grl_test(capsys, str(tmp_path / "bad.test.grl"))
    assert status == 1
    assert f"FAIL z\n  {tmp_path / 'bad.grl'}:2:23: error: unbound variable: nowhere" in out


def test_junit_xml_has_the_structure_ci_systems_read(tmp_path, capsys):
    (tmp_path / "wall.test.grl").write_text(TESTS)
    (tmp_path / "broken.test.grl").write_text("(define-test")
    out = tmp_path / "junit.xml"
    status, _, _ = grl_test(capsys, str(tmp_path), "--junit", str(out))
    assert status == 1
    root = ET.parse(out).getroot()
    assert root.tag == "testsuites"
    assert (root.get("tests"), root.get("failures"), root.get("errors")) == ("3", "1", "1")
    suites = root.findall("testsuite")
    assert [s.get("name") for s in suites] == [
        str(tmp_path / "broken.test.grl"),
        str(tmp_path / "wall.test.grl"),
    ]
    for suite in suites:
        cases = suite.findall("testcase")
        assert suite.get("tests") == str(len(cases))
        for attr in ("failures", "errors", "skipped", "time"):
            assert suite.get(attr) is not None
        for case in cases:
            assert set(case.attrib) >= {"classname", "name", "time", "file", "line"}
            float(case.get("time"))
    wall = {c.get("name"): c for c in suites[1].findall("testcase")}
    assert list(wall["turns away when something appears ahead"]) == []
    (failure,) = wall["keeps its speed"].findall("failure")
    assert failure.get("type") == "expectation"
    assert failure.get("message") == (
        f"{tmp_path / 'wall.test.grl'}:15:3: expectation 2 failed: "
        "(expect (always (> (rt-vector-translation base) 200))): it was false at 1.0 s"
    )
    assert "base = (rt-vector 1.2 150.0)" in failure.text
    assert wall["keeps its speed"].get("line") == "10"
    assert wall["keeps its speed"].get("classname").endswith("wall.test")
    (error,) = suites[0].find("testcase").findall("error")
    assert "syntax error" in error.get("message")


WORLD_TEST = f"""
(load "{WALL}")
(define-test "laps"
  (world corridor)
  (seconds 5)
  (expect (never (> collisions 0)))
  (expect (always (> clearance 150)))
  (expect (eventually (> pose-x 3500))))
"""


def test_the_simulator_fixture_is_deterministic(tmp_path):
    path = tmp_path / "w.test.grl"
    path.write_text(WORLD_TEST)
    tf = read_test_file(str(path))
    first, second = run_test(tf, tf.tests[0]), run_test(read_test_file(str(path)), tf.tests[0])
    assert first.passed and second.passed
    assert len(first.trace) == 101 and first.trace == second.trace
    assert first.summary == second.summary
    assert [(o.cycle, o.values) for o in first.outcomes] == [
        (o.cycle, o.values) for o in second.outcomes
    ]


def test_the_simulator_measures_collisions_and_clearance_for_tests(tmp_path):
    world = tmp_path / "box.json"
    world.write_text('{"name": "box", "size": [2000, 2000], "start": [1000, 1000, 0.0]}')
    path = tmp_path / "w.test.grl"
    path.write_text(
        '(define-output base (rt-vector 0.0 400.0))\n(define-test "into the wall"\n'
        '  (world "box.json")\n  (seconds 4)\n  (expect (never (> collisions 0)))\n'
        "  (expect (eventually (< clearance 10))))\n"
    )
    tf = read_test_file(str(path))
    result = run_test(tf, tf.tests[0])
    collided, close = result.outcomes
    # 1000 mm to the wall, 200 of them the robot's radius: 800 mm at 20 mm a cycle
    assert (collided.passed, close.passed) == (False, True)
    assert close.cycle == 40 and close.values == [("clearance", "0.0")]
    assert collided.cycle == 41 and collided.values == [("collisions", "1")]


def test_a_test_redefines_a_signal_and_starts_a_plan(tmp_path):
    path = tmp_path / "p.test.grl"
    path.write_text(
        "(define-input go #f)\n(define-register n 0)\n"
        "(define-plan (count-up) (set! n (+ n 1)) (set! n (+ n 1)))\n"
        "(define-signal speed 100)\n(define-output base (rt-vector 0.0 speed))\n"
        '(define-test "live"\n  (define-signal speed 250)\n  (start (count-up))\n'
        "  (at 0.1 (define-signal speed 300))\n  (cycles 5)\n"
        "  (expect (within 0.05 (always (= (rt-vector-translation base) 250))))\n"
        "  (expect (after 0.1 (always (= (rt-vector-translation base) 300))))\n"
        "  (expect (eventually (= n 2)))\n  (expect (at-least 1 (falling-edge (running? count-up)))))\n"
    )
    tf = read_test_file(str(path))
    result = run_test(tf, tf.tests[0])
    assert result.passed, [o.why for o in result.outcomes]
    assert [o.cycle for o in result.outcomes] == [2, 4, 2, 2]


def test_ramps_and_a_csv_recording_as_inputs(tmp_path):
    rec = tmp_path / "rec.csv"
    rec.write_text("cycle,time,x\n0,0.0,1.0\n1,0.1,2.0\n2,0.2,3.0\n")
    path = tmp_path / "r.test.grl"
    path.write_text(
        "(define-input x 0.0)\n(define-input y 0.0)\n(define-signal s (+ x y))\n"
        '(define-test "recorded"\n  (inputs-from "rec.csv")\n'
        "  (expect (at-least 3 (= s (* 10 cycle))))\n"
        "  (ramp y 0.0 10.0 0.0 0.1)\n  (expect (always (= s (+ x y)))))\n"
        '(define-test "ramped"\n  (dt 0.25)\n  (cycles 5)\n  (ramp y 0.0 10.0 0.25 0.75)\n'
        "  (expect (exactly 1 (= y 5.0)))\n  (expect (after 0.75 (always (= y 10.0))))\n"
        "  (expect (within 0.25 (always (= y 0.0)))))\n"
    )
    tf = read_test_file(str(path))
    recorded, ramped = (run_test(tf, t) for t in tf.tests)
    assert recorded.cycles == 3  # the recording's length, at its own dt
    assert recorded.seconds == pytest.approx(0.2)
    assert not recorded.passed  # s = x + y: 1, 2 + 10 = 12, 3 + 10 = 13
    assert recorded.outcomes[0].why == "it was true in 0 cycles from 0.0 s to 0.2 s, fewer than 3"
    assert ramped.passed, [o.why for o in ramped.outcomes]


@pytest.mark.slow
def test_an_mcap_recording_is_a_regression_test(tmp_path, capsys):
    rec = tmp_path / "run.mcap"
    assert (
        main(["sim", str(WALL), "--world", "corridor", "--seconds", "2", "--record", str(rec)]) == 0
    )
    path = tmp_path / "replay.test.grl"
    path.write_text(
        f'(load "{WALL}")\n(define-test "as on the robot"\n  (inputs-from "run.mcap")\n'
        "  (expect (always (< front 3000.0)))\n  (expect (never (activation-level corner))))\n"
    )
    capsys.readouterr()
    status, out, _ = grl_test(capsys, str(path))
    assert status == 0, out
    assert out.splitlines()[0] == "PASS as on the robot (1.95 s, 40 cycles)"


@pytest.mark.slow
def test_j_gives_the_serial_results(tmp_path, capsys):
    for name in ("a", "b"):
        (tmp_path / f"{name}.test.grl").write_text(TESTS + WORLD_TEST.split(f'(load "{WALL}")')[1])
    serial = grl_test(capsys, str(tmp_path), "--junit", str(tmp_path / "s.xml"))
    parallel = grl_test(capsys, str(tmp_path), "-j", "2", "--junit", str(tmp_path / "p.xml"))
    assert serial == parallel
    assert serial[0] == 1 and serial[1].count("PASS") == 4

    def cases(xml):
        root = ET.parse(xml).getroot()
        return [(c.get("name"), [(f.tag, f.text) for f in c]) for c in root.iter("testcase")]

    assert cases(tmp_path / "s.xml") == cases(tmp_path / "p.xml")


NOISY = f"""
(load "{WALL}")
(define-test "noisy laps"
  (world corridor)
  (noise (sonar 30) (odometry 0.05))
  (seconds 3)
  (expect (always (> clearance 100)))
  (expect (eventually (> front 0))))
"""


def test_a_noisy_run_depends_only_on_its_seed(tmp_path):
    path = tmp_path / "n.test.grl"
    path.write_text(NOISY)
    tf = read_test_file(str(path))
    first, again = run_test(tf, tf.tests[0]), run_test(tf, tf.tests[0])
    other = run_test(tf, tf.tests[0], Options(seed=1))
    assert first.seed == 0 and other.seed == 1
    assert first.trace == again.trace and first.summary == again.summary
    assert [o.values for o in first.outcomes] == [o.values for o in again.outcomes]
    assert [o.values for o in first.outcomes] != [o.values for o in other.outcomes]
    path.write_text(NOISY.replace("(seconds 3)", "(seconds 3) (seed 1)"))
    seeded = read_test_file(str(path))
    assert run_test(seeded, seeded.tests[0]).trace == other.trace  # (seed N) as --seed N


def test_plots_writes_the_picture_of_each_failing_run(tmp_path, capsys):
    pytest.importorskip("matplotlib")  # the plot extra; the test extra has it
    (tmp_path / "wall.test.grl").write_text(TESTS)
    (tmp_path / "w.test.grl").write_text(
        WORLD_TEST.replace("(> clearance 150)", "(> clearance 400)")
    )
    status, out, _ = grl_test(capsys, str(tmp_path), "--plots", str(tmp_path / "pictures"))
    assert status == 1
    written = sorted(p.name for p in (tmp_path / "pictures").iterdir())
    assert written == ["w.test-laps.png", "wall.test-keeps-its-speed.png"]  # failures only
    assert f"  picture: {tmp_path / 'pictures' / 'w.test-laps.png'}" in out.splitlines()
    for name in written:
        assert (tmp_path / "pictures" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
