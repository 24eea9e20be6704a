"""The bundled examples travel with the package (issue 16): listed, run by name from
any folder, copied out. (CI also builds the wheel and runs the main job from it.)"""

from __future__ import annotations

from pathlib import Path

from grl.bundled import EXAMPLES, bundled_files, example_names, program_path

ROOT = Path(__file__).resolve().parent.parent


def test_the_package_sees_the_examples_folder():
    assert sorted(p.name for p in EXAMPLES.glob("*.grl")) == sorted(
        p.name for p in (ROOT / "examples").glob("*.grl")
    )
    assert "wall-follow" in example_names()


def test_grl_examples_lists_each_with_its_summary(grl_cli, tmp_path):
    r = grl_cli("examples", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()[:-1]
    apart = lines.index('libraries, for (include "NAME.grl") in a program, not run by themselves:')
    programs = {line.split()[0]: line for line in lines[:apart]}
    libraries = {line.split()[0]: line for line in lines[apart + 1 :]}
    assert sorted([*programs, *libraries]) == example_names()
    assert list(libraries) == ["go-to"]  # it defines no output: patrol and fetch include it
    assert "follow the wall on the robot's right" in programs["wall-follow"]


def test_every_listed_program_runs_in_the_simulator(grl_cli, tmp_path):
    r = grl_cli("examples", cwd=tmp_path)
    lines = r.stdout.splitlines()
    apart = next(i for i, line in enumerate(lines) if line.startswith("libraries"))
    for name in (line.split()[0] for line in lines[:apart]):
        r = grl_cli("sim", name, "--seconds", "1", "--quiet", cwd=tmp_path)
        assert r.returncode == 0, (name, r.stderr)


def test_a_library_is_not_run_by_itself(grl_cli, tmp_path):
    r = grl_cli("sim", "go-to", cwd=tmp_path)
    assert r.returncode == 1
    assert r.stderr == (
        "error: go-to is a library of the bundled examples, used by fetch and patrol: it "
        "defines no output, so it is not run by itself; include it in a program with "
        '(include "go-to.grl")\n'
    )
    (tmp_path / "go-to.grl").write_text("(define-output base (rt-vector 0.0 0.0))\n")
    r = grl_cli(
        "sim", "go-to.grl", "--seconds", "1", "--quiet", cwd=tmp_path
    )  # the user's own file
    assert r.returncode == 0, r.stderr


def test_a_misspelt_example_name_suggests_the_bundled_one(grl_cli, tmp_path):
    for text in ("patroll", "patroll.grl"):
        r = grl_cli("sim", text, cwd=tmp_path)
        assert r.returncode == 1
        assert r.stderr == (
            f"error: cannot read {text}: no such file, nor a bundled example of that name "
            "(did you mean patrol? grl examples lists them)\n"
        )
    r = grl_cli("sim", "zzqqxx", cwd=tmp_path)  # nothing close: the reader's own words
    assert r.returncode == 1
    assert r.stderr == "error: cannot read zzqqxx: No such file or directory\n"


def test_an_example_runs_by_name_from_any_folder(grl_cli, tmp_path):
    r = grl_cli("sim", "wall-follow", "--world", "corridor", "--seconds", "10", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "collisions: 0" in r.stdout
    r = grl_cli("check", "patrol.grl", cwd=tmp_path)  # its include of go-to.grl resolves too
    assert r.returncode == 0, r.stderr


def test_a_file_of_that_name_wins_over_the_example(tmp_path):
    (tmp_path / "patrol").write_text("(define-output base (rt-vector 0.0 0.0))\n")
    assert program_path(str(tmp_path / "patrol")) == str(tmp_path / "patrol")
    assert program_path("no-such-example") == "no-such-example"


def test_a_folder_of_that_name_does_not_hide_the_example(grl_cli, tmp_path):
    (tmp_path / "wall-follow").mkdir()  # what `grl compile wall-follow -o wall-follow` made
    r = grl_cli("run", "wall-follow", "--cycles", "2", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("cycle,time,base\n")


def test_copy_writes_them_and_keeps_the_users_edits(grl_cli, tmp_path):
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "wander.grl").write_text("; mine\n")
    r = grl_cli("examples", "--copy", "out", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    copied = len(bundled_files()) - 1  # the .grl files and tour.ipynb, not wander.grl
    assert r.stdout == (
        f"copied {copied} files (the examples and the tour notebook) into out "
        "(1 already there were kept)\n"
    )
    assert (tmp_path / "out" / "wander.grl").read_text() == "; mine\n"
    for name in ("patrol.grl", "go-to.grl", "tour.ipynb"):
        assert (tmp_path / "out" / name).read_bytes() == (ROOT / "examples" / name).read_bytes()
    r = grl_cli("check", "out/patrol.grl", cwd=tmp_path)  # the copy's include finds its go-to.grl
    assert r.returncode == 0, r.stderr
