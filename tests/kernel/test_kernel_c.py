"""The kernel on the C back end (`grl kernel install --backend c`, the kernelspec
`grl-c`): its session's step functions run native; a program C refuses runs on Python,
said once in the cell's output; without a C compiler the kernel starts on Python and its
first cell says why."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from .conftest import TIMEOUT, run, start, stop, text

pytestmark = pytest.mark.slow  # kernel processes


@pytest.fixture(scope="module")
def c_kernel_home(jupyter_home):
    done = subprocess.run(
        [sys.executable, "-m", "grl", "kernel", "install", "--backend", "c", "--prefix",
         str(jupyter_home / "prefix")],
        capture_output=True, text=True, timeout=TIMEOUT,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "installed the kernel GRL (C back end) (grl-c)" in done.stdout
    return jupyter_home


def test_the_c_kernelspec_names_its_back_end(c_kernel_home):
    folder = c_kernel_home / "prefix" / "share" / "jupyter" / "kernels" / "grl-c"
    spec = json.loads((folder / "kernel.json").read_text())
    assert spec["display_name"] == "GRL (C back end)"
    assert spec["env"] == {"GRL_KERNEL_BACKEND": "c"}
    assert spec["argv"][1:4] == ["-P", "-m", "grl.kernel"]


def test_a_c_kernel_runs_native_and_says_a_refusal_once(c_kernel_home, tmp_path, monkeypatch):
    monkeypatch.setenv("GRL_CACHE", str(tmp_path / "cache"))
    km, kc = start("grl-c")
    try:
        info = kc.kernel_info(reply=True, timeout=TIMEOUT)["content"]
        assert info["banner"].endswith("on the C back end")
        reply, out = run(kc, ",pause\n(define-input x 2.0)\n(define-signal y (* x 21.0))\n,step 2")
        assert reply["status"] == "ok", text(out)
        assert "cannot compile" not in text(out)
        assert list((tmp_path / "cache" / "native").glob("*"))  # a library was built
        reply, out = run(kc, "(define-signal mode (if (> x 1.0) 'fast 'slow))")
        assert reply["status"] == "ok", text(out)
        said = text(out)
        assert said.count("the C back end cannot compile this program") == 1, said
        assert "a symbol" in said and "it runs on Python" in said
        assert "FallbackWarning" not in said and "Traceback" not in said
    finally:
        stop(km, kc)


def test_without_a_c_compiler_the_c_kernel_runs_on_python(c_kernel_home, monkeypatch):
    monkeypatch.setenv("CC", "no-such-compiler-here")
    km, kc = start("grl-c")
    try:
        info = kc.kernel_info(reply=True, timeout=TIMEOUT)["content"]
        assert not info["banner"].endswith("on the C back end")
        reply, out = run(kc, "(define-signal y 1.0)")
        assert reply["status"] == "ok"
        said = text(out)
        assert "needs a C compiler: no-such-compiler-here not found" in said, said
        assert "this kernel runs on the Python back end" in said
        reply, out = run(kc, "(define-signal z 2.0)")
        assert "C compiler" not in text(out)  # said once
    finally:
        stop(km, kc)
