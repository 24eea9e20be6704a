"""`grl kernel install` / `uninstall`, and a kernel's shutdown."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import pytest

from .conftest import TIMEOUT, result, run, start, stop, text


def kernelspecs(jupyter_path: str) -> dict:
    done = subprocess.run(
        [sys.executable, "-m", "jupyter", "kernelspec", "list", "--json"],
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
        env={**os.environ, "JUPYTER_PATH": jupyter_path},
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)["kernelspecs"]


def test_install_into_a_prefix_is_listed_and_uninstall_removes_it(grl_cli, jupyter_home, tmp_path):
    done = grl_cli("kernel", "install", "--prefix", str(tmp_path))
    assert done.returncode == 0, done.stderr
    folder = tmp_path / "share" / "jupyter" / "kernels" / "grl"
    spec = json.loads((folder / "kernel.json").read_text())
    assert spec["display_name"] == "GRL"
    assert spec["argv"][1:4] == ["-P", "-m", "grl.kernel"]
    found = kernelspecs(str(tmp_path / "share" / "jupyter"))
    assert found["grl"]["resource_dir"] == str(folder)
    done = grl_cli("kernel", "uninstall", "--prefix", str(tmp_path))
    assert done.returncode == 0 and not folder.exists()
    done = grl_cli("kernel", "uninstall", "--prefix", str(tmp_path))
    assert done.returncode == 1
    assert "no grl kernel is installed there" in done.stderr
    assert "Traceback" not in done.stderr


def test_install_options_exclude_each_other(grl_cli, jupyter_home, tmp_path):
    done = grl_cli("kernel", "install", "--user", "--prefix", str(tmp_path))
    assert done.returncode == 2 and "not allowed with argument" in done.stderr


def test_shutdown_stops_the_loop_and_the_kernel(jupyter_home):
    km, kc = start("grl")
    try:
        reply, out = run(kc, "(define-output base (rt-vector 0.0 100.0))\n,sim arena\n,run")
        assert reply["status"] == "ok", text(out)
        kc.shutdown()
        reply = kc.get_control_msg(timeout=TIMEOUT)
        assert reply["msg_type"] == "shutdown_reply" and reply["content"]["status"] == "ok"
        deadline = time.monotonic() + TIMEOUT
        while km.is_alive() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not km.is_alive()
        # 0, not the status of the kernel's exit watchdog (grl/kernel/app.py): the
        # teardown itself ended, the watchdog did not have to end it
        assert km.provisioner.process.returncode == 0
    finally:
        stop(km, kc, now=True)


@pytest.mark.slow
def test_a_folder_named_grl_where_the_kernel_starts_does_not_hide_grl(jupyter_home, tmp_path):
    # Jupyter starts a kernel in the notebook's folder; a checkout or a project folder
    # named grl there is not the package the kernelspec was installed with
    (tmp_path / "grl").mkdir()
    (tmp_path / "grl" / "__init__.py").write_text("raise ImportError('the wrong grl')\n")
    (tmp_path / "here.grl").write_text("(define here 42)\n")
    km, kc = start("grl", cwd=str(tmp_path))
    try:
        reply, out = run(kc, '(load "here.grl")\nhere')  # the working folder is still its own
        assert reply["status"] == "ok", text(out)
        assert result(out) == "42"
    finally:
        stop(km, kc)
