"""The docs cannot drift from what grl does (issue 16).

Every fenced block of the README and docs/ is checked, by its language:
- `scheme`: an excerpt of a bundled example (every code line stands in that file), or
  a program that loads: a page's blocks are evaluated in order in one Runtime per page,
  after the page's prelude (an HTML comment `<!-- prelude ... -->` holding the inputs
  and signals its snippets take as given), each block one transaction;
- `sh`: every `grl` command of the offline subcommands runs as shown and exits 0 (in a
  scratch folder that has the examples); a `$ grl ...` line followed by output must
  print exactly that output;
- `python`: the block runs, and each `# → value` comment is what its expression gives.
A block that is a form's template, not a program (`(define-action (name ...) ...)`),
is preceded by the comment `<!-- template -->` and only has to read; so is a block that
needs a peer (`<!-- template: needs a robot ... -->`), which its own tests run. A page's Python
blocks may rest on a `<!-- python prelude ... -->` comment; in a notebook's page an
untagged block that starts `%%grl` is evaluated as that cell magic does.
"""

from __future__ import annotations

import os
import re
import shlex
from pathlib import Path

import pytest

from grl import GrlError, Runtime
from grl.reader import read_all, write_string

ROOT = Path(__file__).resolve().parent.parent
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
EXAMPLES = ROOT / "examples"
OFFLINE = {"run", "check", "sim", "read", "scheme", "show", "examples", "repl", "test"}
NEEDS_A_PEER = ("--foxglove", "--realtime", "--robot", "--connect", "--listen")
BLOCK = re.compile(r"(<!-- template[^>]*-->\n)?```(\w+)\n(.*?)```", re.S)


def blocks(kind: str) -> list:
    out = []
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for m in BLOCK.finditer(text):
            if m.group(2) == kind:
                line = text[: m.start(3)].count("\n") + 1
                out.append(pytest.param(m.group(3), bool(m.group(1)), id=f"{page.name}:{line}"))
    return out


def code_lines(text: str) -> list[str]:
    lines = []
    for line in text.splitlines():
        code = line.split(";", 1)[0].replace("...", "").strip()
        if code.strip(")"):  # an elided part (`...`) and its closing parens are not code
            lines.append(" ".join(code.split()))
    return lines


def example_texts() -> dict[str, str]:
    return {p.name: " ".join(p.read_text(encoding="utf-8").split()) for p in EXAMPLES.glob("*.grl")}


PRELUDE = re.compile(r"<!-- prelude\n(.*?)-->", re.S)


@pytest.mark.parametrize("page", [pytest.param(p, id=p.name) for p in PAGES])
def test_scheme_blocks_are_real(page):
    text = page.read_text(encoding="utf-8")
    rt = Runtime()
    prelude = PRELUDE.search(text)
    if prelude:
        rt.eval(prelude.group(1), f"<{page.name} prelude>")
    bodies = example_texts()
    wrong = []
    for m in BLOCK.finditer(text):
        if m.group(2) != "scheme":
            continue
        code, where = m.group(3), f"{page.name}:{text[: m.start(3)].count(chr(10)) + 1}"
        read_all(code, where)  # every block reads
        if m.group(1):
            continue  # a template
        if all(any(line in body for body in bodies.values()) for line in code_lines(code)):
            continue  # excerpts of the examples, word for word
        try:
            rt.eval(code, where)
        except GrlError as e:
            wrong.append(f"{where}: {e.format().splitlines()[0]}")
    assert not wrong, "blocks that are neither an example's excerpt nor load:\n" + "\n".join(wrong)


@pytest.fixture(scope="module")
def scratch(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("docs")
    (folder / "examples").symlink_to(EXAMPLES)
    return folder


def commands(text: str) -> list[tuple[str, list[str]]]:
    """(command, the output shown under a `$ ` command) of an sh block."""
    out: list[tuple[str, list[str]]] = []
    shown = any(line.startswith("$ ") for line in text.splitlines())
    for line in text.splitlines():
        if shown and not line.startswith("$ "):
            if out:
                out[-1][1].append(line)
            continue
        out.append((line.removeprefix("$ ").split("#", 1)[0].strip(), []))
    return out


def runnable(command: str) -> bool:
    words = shlex.split(command) if command else []
    return (
        len(words) > 1
        and words[0] == "grl"
        and words[1] in OFFLINE
        and not any(w in NEEDS_A_PEER for w in words)
        and not any(
            re.fullmatch(r"\[?[A-Z][A-Z_]*(\.\w+)?\]?", w) or "[" in w for w in words
        )  # a usage line: FILE, [--sim [WORLD]]
        and "|" not in command
    )


def sh_blocks() -> list:
    """The sh blocks; one that runs a command on an MCAP file is slow: its writer is a
    process."""
    return [
        pytest.param(*p.values, id=p.id, marks=pytest.mark.slow) if _records(p.values[0]) else p
        for p in blocks("sh")
    ]


def _records(text: str) -> bool:
    return any(".mcap" in command for command, _ in commands(text) if runnable(command))


@pytest.mark.parametrize("text, template", sh_blocks())
def test_sh_commands_run_as_shown(text, template, scratch, grl_cli):
    """Each command as shown runs (in process: tests/conftest.py's grl_cli, in a scratch
    folder) and prints what the page shows under it."""
    for command, output in commands(text):
        if not runnable(command):
            continue
        r = grl_cli(*shlex.split(command)[1:], cwd=scratch)
        assert r.returncode == 0, f"{command}\n{r.stderr}"
        if output:
            assert r.stdout.splitlines() == output, command


def results(text: str) -> list[tuple[str, str]]:
    """(expression, shown value) of each `expression  # → value` line."""
    out = []
    for line in text.splitlines():
        if "# →" in line:
            expr, value = line.split("# →", 1)
            out.append((expr.strip(), value.strip()))
    return out


@pytest.mark.parametrize("page", [pytest.param(p, id=p.name) for p in PAGES])
def test_python_blocks_run_and_give_what_they_say(page, scratch, monkeypatch):
    """A page's Python blocks run in order in one namespace; a notebook cell's block
    (IPython `%` magics) is the kernel tests' business."""
    monkeypatch.chdir(scratch)
    namespace: dict = {}
    text = page.read_text(encoding="utf-8")
    prelude = re.search(r"<!-- python prelude\n(.*?)-->", text, re.S)
    if prelude:
        exec(prelude.group(1), namespace)
    for m in re.finditer(r"(<!-- template[^>]*-->\n)?```(\w*)\n(.*?)```", text, re.S):
        code = m.group(3)
        if m.group(1):
            continue
        if m.group(2) == "python":
            _run_python(
                "\n".join(line for line in code.splitlines() if not line.startswith("%")), namespace
            )
        elif m.group(2) == "" and code.startswith("%%grl\n"):  # the cell magic's cell
            namespace.setdefault("rt", Runtime()).eval(code.split("\n", 1)[1], "<grl-cell>")


def _run_python(text: str, namespace: dict) -> None:
    shown = dict(results(text))
    for statement in _statements(text):
        expr = statement.split("#", 1)[0].strip()
        if statement.split("# →", 1)[0].strip() in shown:
            value = eval(expr, namespace)  # the docs' own example
            want = shown[statement.split("# →", 1)[0].strip()]
            got = write_string(value) if not isinstance(value, (int, float)) else repr(value)
            assert got == want, f"{expr} gave {got}, the docs say {want}"
        else:
            exec(statement, namespace)


def _statements(text: str) -> list[str]:
    """The block's top-level statements, each with the lines that continue it."""
    out: list[str] = []
    for line in text.splitlines():
        if out and (line.startswith((" ", "\t", ")", "]", "}")) or _open(out[-1])):
            out[-1] += "\n" + line
        elif line.strip():
            out.append(line)
    return out


def _open(text: str) -> bool:
    code = "\n".join(line.split("#", 1)[0] for line in text.splitlines())
    return code.count("(") > code.count(")") or code.count("[") > code.count("]")


def test_every_page_has_been_looked_at():
    assert len(PAGES) >= 10 and os.path.exists(ROOT / "docs" / "tutorial.md")
