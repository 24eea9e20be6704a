"""The bundled examples travel with the package (issue 16): listed, run by name from
any folder, copied out. (CI also builds the wheel and runs the main job from it.)"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from grl.bundled import EXAMPLES, example_names, program_path

ROOT = Path(__file__).resolve().parent.parent


def grl(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "grl", *args], capture_output=True, text=True, cwd=cwd, timeout=120
    )


def test_the_package_sees_the_examples_folder():
    assert sorted(p.name for p in EXAMPLES.glob("*.grl")) == sorted(
        p.name for p in (ROOT / "examples").glob("*.grl")
    )
    assert "wall-follow" in example_names()


def test_grl_examples_lists_each_with_its_summary(tmp_path):
    r = grl("examples", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    listed = {line.split()[0]: line for line in r.stdout.splitlines()[:-1]}
    assert sorted(listed) == example_names()
    assert "follow the wall on the robot's right" in listed["wall-follow"]


def test_an_example_runs_by_name_from_any_folder(tmp_path):
    r = grl("sim", "wall-follow", "--world", "corridor", "--seconds", "10", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "collisions: 0" in r.stdout
    r = grl("check", "patrol.grl", cwd=tmp_path)  # its include of go-to.grl resolves too
    assert r.returncode == 0, r.stderr


def test_a_file_of_that_name_wins_over_the_example(tmp_path):
    (tmp_path / "patrol").write_text("(define-output base (rt-vector 0.0 0.0))\n")
    assert program_path(str(tmp_path / "patrol")) == str(tmp_path / "patrol")
    assert program_path("no-such-example") == "no-such-example"


def test_copy_writes_them_and_keeps_the_users_edits(tmp_path):
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "wander.grl").write_text("; mine\n")
    r = grl("examples", "--copy", "out", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(f"copied {len(example_names()) - 1} examples into out")
    assert (tmp_path / "out" / "wander.grl").read_text() == "; mine\n"
    assert (tmp_path / "out" / "patrol.grl").read_text() == (
        ROOT / "examples" / "patrol.grl"
    ).read_text()
