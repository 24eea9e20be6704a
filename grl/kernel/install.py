"""`grl kernel install` and `grl kernel uninstall`: the `grl` kernelspec.

The spec runs this Python (`python -P -m grl.kernel -f {connection_file}`), so the kernel
sees the same grl as the command that installed it. Jupyter starts a kernel in the
notebook's folder, and `python -m` would put that folder first on sys.path: a folder named
`grl` there (a checkout of grl, the user's own project) would be imported instead of the
installed package. `-P` (Python 3.11) leaves it off; the kernel's working folder, where
`(load "x.grl")` looks, is still the notebook's.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile

from grl.errors import GrlError

NAME = "grl"
DISPLAY_NAME = "GRL"
KERNELS = {"python": (NAME, DISPLAY_NAME), "c": ("grl-c", "GRL (C back end)")}
"""Each back end's kernelspec: its name and the name a notebook shows."""
BACKEND = "GRL_KERNEL_BACKEND"
"""The variable the C kernel's spec sets: the back end its session runs on."""


def spec(backend: str = "python") -> dict:
    """The kernel.json of the grl kernel running on `backend`."""
    out = {
        "argv": [sys.executable, "-P", "-m", "grl.kernel", "-f", "{connection_file}"],
        "display_name": KERNELS[backend][1],
        "language": "grl",
        "interrupt_mode": "signal",
        "metadata": {"debugger": False},
    }
    if backend != "python":
        out["env"] = {BACKEND: backend}
    return out


def _kernelspecs():
    try:
        from jupyter_client.kernelspec import KernelSpecManager
    except ImportError:
        raise GrlError("the kernel needs Jupyter: pip install 'grl[jupyter]'") from None
    return KernelSpecManager()


def install(user: bool = False, prefix: str | None = None, backend: str = "python") -> str:
    """Write the kernelspec for the user, or under `prefix`; the folder written."""
    manager = _kernelspecs()
    with tempfile.TemporaryDirectory() as folder:
        with open(os.path.join(folder, "kernel.json"), "w", encoding="utf-8") as f:
            json.dump(spec(backend), f, indent=2)
        try:
            return manager.install_kernel_spec(
                folder, KERNELS[backend][0], user=user, prefix=prefix
            )
        except OSError as e:
            raise GrlError(
                f"cannot install the kernel: {e.strerror}: {e.filename} "
                "(--user installs it for you alone)"
            ) from None


def kernels_folder(user: bool = False, prefix: str | None = None) -> str:
    """Where `install` puts kernelspecs under `prefix`, or for the user."""
    from jupyter_core.paths import jupyter_data_dir

    if prefix:
        return os.path.join(prefix, "share", "jupyter", "kernels")
    return os.path.join(jupyter_data_dir(), "kernels")


def uninstall(
    user: bool = False, prefix: str | None = None, anywhere: bool = True, backend: str = "python"
) -> str:
    """Remove the grl kernelspec of `backend` (from where these options say, or wherever
    Jupyter finds it first); the folder removed."""
    manager = _kernelspecs()
    name = KERNELS[backend][0]
    if anywhere:
        found = manager.find_kernel_specs().get(name)
    else:
        found = os.path.join(kernels_folder(user, prefix), name)
        found = found if os.path.isdir(found) else None
    if not found:
        raise GrlError("no grl kernel is installed there")
    try:
        shutil.rmtree(found)
    except OSError as e:
        raise GrlError(f"cannot remove the kernel: {e.strerror}: {e.filename}") from None
    return found


def _place(args: argparse.Namespace) -> tuple[bool, str | None]:
    if args.sys_prefix:
        return False, sys.prefix
    return args.user, args.prefix


def _install(args: argparse.Namespace) -> int:
    user, prefix = _place(args)
    folder = install(user=user or not prefix, prefix=prefix, backend=args.backend)
    name, shown = KERNELS[args.backend]
    print(f"installed the kernel {shown} ({name}) in {folder}")
    return 0


def _uninstall(args: argparse.Namespace) -> int:
    user, prefix = _place(args)
    folder = uninstall(user, prefix, anywhere=not (user or prefix), backend=args.backend)
    print(f"removed {folder}")
    return 0


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Add `kernel install` and `kernel uninstall` to the `grl` command line."""
    from grl.backends.cli import add_backend_option

    k = sub.add_parser("kernel", help="the GRL kernel for Jupyter (JupyterLab, VS Code)")
    actions = k.add_subparsers(dest="kernel_command", required=True)
    for name, run, what in (
        ("install", _install, "write the kernelspec 'grl' ('grl-c' with --backend c)"),
        ("uninstall", _uninstall, "remove the kernelspec 'grl' ('grl-c' with --backend c)"),
    ):
        a = actions.add_parser(name, help=what)
        where = a.add_mutually_exclusive_group()
        where.add_argument(
            "--user", action="store_true", help="for the current user (the default for install)"
        )
        where.add_argument(
            "--sys-prefix",
            action="store_true",
            help="in this Python's prefix (a virtualenv's, say)",
        )
        where.add_argument(
            "--prefix", default=None, metavar="DIR", help="under DIR/share/jupyter/kernels"
        )
        add_backend_option(
            a,
            help="the kernel whose session runs on this back end: c is the kernelspec "
            "'grl-c', 'GRL (C back end)' (docs/c-backend.md)",
        )
        a.set_defaults(run=run)
