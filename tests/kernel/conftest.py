"""Kernels for the tests: the grl kernelspec installed into a temporary prefix, every
Jupyter and IPython folder temporary too, kernels on 127.0.0.1, each shut down."""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Iterator

import pytest

jupyter_client = pytest.importorskip("jupyter_client", reason="needs grl[jupyter]")
pytest.importorskip("ipykernel", reason="needs grl[jupyter]")

TIMEOUT = 60  # seconds: a bound that stops a hang, never a measure


@pytest.fixture(scope="session")
def jupyter_home(tmp_path_factory) -> Iterator:
    """A prefix with the grl kernelspec (installed by `grl kernel install --prefix`),
    and the environment that makes Jupyter look only there."""
    home = tmp_path_factory.mktemp("jupyter")
    done = subprocess.run(
        [sys.executable, "-m", "grl", "kernel", "install", "--prefix", str(home / "prefix")],
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
    )
    assert done.returncode == 0, done.stderr
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("JUPYTER_PATH", str(home / "prefix" / "share" / "jupyter"))
        for var, folder in (
            ("JUPYTER_RUNTIME_DIR", "runtime"),
            ("JUPYTER_DATA_DIR", "data"),
            ("JUPYTER_CONFIG_DIR", "config"),
            ("IPYTHONDIR", "ipython"),
            ("MPLCONFIGDIR", "mpl"),
        ):
            mp.setenv(var, str(home / folder))
        mp.setenv("JUPYTER_PLATFORM_DIRS", "1")
        yield home


def start(name: str, cwd: str | None = None):
    """A started kernel of the kernelspec `name` (in the folder `cwd`, as Jupyter starts
    one in its notebook's folder) and a ready client."""
    from jupyter_client.manager import KernelManager

    km = KernelManager(kernel_name=name, ip="127.0.0.1", transport="tcp")
    km.start_kernel(**({"cwd": cwd} if cwd else {}))
    kc = km.client()
    kc.start_channels()
    try:
        kc.wait_for_ready(timeout=TIMEOUT)
    except RuntimeError:
        stop(km, kc)
        raise
    return km, kc


def stop(km, kc, now: bool = False) -> None:
    """The client's channels closed and the kernel shut down; a kernel that ended by itself
    still has its manager's sockets and zmq context here: those are closed too (left to the
    garbage collector, the context's term() waits for them forever, in whatever test runs
    then)."""
    kc.stop_channels()
    if km.is_alive():
        km.shutdown_kernel(now=now)
    else:
        km.cleanup_resources()


@pytest.fixture(scope="module")
def grl_kernel(jupyter_home):
    """One GRL kernel for a test module (the tests share its session)."""
    km, kc = start("grl")
    yield km, kc
    stop(km, kc)


def run(kc, code: str, timeout: float = TIMEOUT) -> tuple[dict, list[dict]]:
    """Execute `code`: the reply's content, and the cell's output messages."""
    out: list[dict] = []

    def keep(msg: dict) -> None:
        if msg["msg_type"] in ("stream", "execute_result", "display_data", "error"):
            out.append(msg)

    # stop_on_error=False: the tests send a cell only after the last one's reply, so
    # there is never a queue to abort; with True, ipykernel 7 aborts a cell that reaches
    # it between an error's reply and its "stop aborting" message (a race of its shell
    # thread: a cell sent at once after an interrupted one came back "aborted")
    reply = kc.execute_interactive(code, timeout=timeout, output_hook=keep, stop_on_error=False)
    return reply["content"], out


def text(out: list[dict]) -> str:
    """Everything the cell wrote and showed as text."""
    parts = []
    for m in out:
        c = m["content"]
        parts.append(
            c.get("text")
            or c.get("data", {}).get("text/plain", "")
            or "\n".join(c.get("traceback", []))
        )
    return "\n".join(p.rstrip("\n") for p in parts)


def result(out: list[dict]) -> str | None:
    """The cell's execute_result text, if it had one."""
    for m in out:
        if m["msg_type"] == "execute_result":
            return m["content"]["data"]["text/plain"]
    return None
