"""Building a native step function (docs/c-backend.md, "Runtime(backend="c")"): a
program's C compiled through `cffi` with the system C compiler into a shared library,
kept in a cache folder under a hash of everything that went into it, and loaded."""

from __future__ import annotations

import functools
import hashlib
import importlib.machinery
import importlib.util
import os
import platform
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import threading
from pathlib import Path
from typing import Any

from grl.errors import GrlError

from .program import CProgram

PREFIX = "program"  # the C names: program_state, program_step, ...
VERSION = "4"  # of the glue below and of how it is built: part of the cache key
FLAGS = ["-g0", "-ffp-contract=off"]  # after Python's own (-O3 -g ...): these win
"""-ffp-contract=off: no fused multiply-add, so each operation rounds as Python's does."""
BIG = 4000  # lines of C: a longer program is compiled -O1, a shorter one -O2
"""A large program's step function comes in parts of at most 400 lines (large.py), so
gcc's time grows with the program: at 10,000 signals (33,000 lines) -O0 2 s, -O1 10 s,
-O2 22 s (one function of 21,000 lines took -O1 25 s); the 1,000-signal network's cycle
takes 1.3-1.7 us at -O2, 2.1-3.0 at -O1, 4.0-4.4 at -O0."""
NATIVE = "-march=native"
"""The library runs where it is built: the host's own instructions (AVX on x86-64 halves
the 1,000-signal cycle: its three-operand forms). The IEEE results are the same (no fused
multiply-add, above; no fast-math), so the CPU is part of the cache key, not of the values."""

_GLUE = f"""
int grl_native_step(const {PREFIX}_state *from, {PREFIX}_state *to,
        const {PREFIX}_inputs *in, {PREFIX}_outputs *out,
        double time, double dt, int64_t cycle) {{
    *to = *from;  /* what the cycle does not write */
    return {PREFIX}_next(from, to, in, out, time, dt, cycle);
}}
"""
_GLUE_DECL = f"""
int grl_native_step(const {PREFIX}_state *from, {PREFIX}_state *to,
        const {PREFIX}_inputs *in, {PREFIX}_outputs *out,
        double time, double dt, int64_t cycle);
"""

loaded: dict[str, Any] = {}  # hash → the module (ffi, lib) loaded in this process
_building = threading.Lock()


def cache_dir() -> Path:
    """Where compiled step functions are kept: $GRL_CACHE, else $XDG_CACHE_HOME/grl, else
    ~/.cache/grl (a folder `native` in it)."""
    root = os.environ.get("GRL_CACHE")
    if root:
        return Path(root) / "native"
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg) if xdg else Path.home() / ".cache"
    return base / "grl" / "native"


def compiler() -> list[str]:
    """The C compiler command Python's build tools run: $CC, else the one Python was
    built with."""
    cc = os.environ.get("CC") or sysconfig.get_config_var("CC") or "cc"
    return shlex.split(cc)


def check_compiler() -> None:
    """A GrlError unless there is a C compiler to build native step functions with."""
    try:
        import cffi  # type: ignore[import-untyped]  # noqa: F401  (cffi has no stubs)
    except ImportError:
        raise GrlError(
            'Runtime(backend="c") needs cffi: pip install "grl[native]" (or cffi)'
        ) from None
    if os.name == "nt":  # MSVC: found by the build tools themselves
        return
    cmd = compiler()
    if not cmd or shutil.which(cmd[0]) is None:
        raise GrlError(
            f'Runtime(backend="c") needs a C compiler: {cmd[0] if cmd else "cc"} not found '
            '(install gcc or clang, set CC, or use backend="python")'
        )


def _key(program: CProgram) -> str:
    import cffi

    h = hashlib.sha256()
    flags = _flags(program)
    for part in (
        VERSION,
        cffi.__version__,
        sys.version,
        str(sysconfig.get_config_var("EXT_SUFFIX")),
        " ".join(compiler()),
        " ".join(flags),
        _host() if NATIVE in flags else "",
        program.header,
        program.source,
    ):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()[:24]


def load(program: CProgram) -> Any:
    """The compiled module of `program` (its `ffi` and `lib`): from this process, from
    the cache, or compiled now and put in the cache."""
    key = _key(program)
    module = loaded.get(key)
    if module is not None:
        return module
    with _building:
        module = loaded.get(key)
        if module is None:
            module = loaded[key] = _load_or_build(program, f"_grl_native_{key}")
    return module


def _load_or_build(program: CProgram, name: str) -> Any:
    suffix = str(sysconfig.get_config_var("EXT_SUFFIX") or ".so")
    folder = cache_dir()
    path = folder / (name + suffix)
    if not path.exists():
        _build(program, name, folder, path)
    loader = importlib.machinery.ExtensionFileLoader(name, str(path))
    spec = importlib.util.spec_from_file_location(name, str(path), loader=loader)
    assert spec is not None
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def _build(program: CProgram, name: str, folder: Path, path: Path) -> None:
    check_compiler()
    folder.mkdir(parents=True, exist_ok=True)
    flags = _flags(program)
    try:
        _compile(program, name, folder, flags, path)
    except GrlError:
        if NATIVE not in flags:
            raise
        # a compiler that took -march=native alone but not in the build's own flags (a
        # Python built for two architectures at once): the portable build, as good
        _compile(program, name, folder, [f for f in flags if f != NATIVE], path)


def _compile(program: CProgram, name: str, folder: Path, flags: list[str], path: Path) -> None:
    """The library built in a temporary folder in `folder` and moved to `path` (a
    GrlError with the compiler's last line if it fails)."""
    import cffi

    with tempfile.TemporaryDirectory(prefix="build-", dir=folder) as tmp:
        header = f"{PREFIX}.h"
        Path(tmp, header).write_text(program.header)
        ffi = cffi.FFI()
        ffi.cdef(_declarations(program.header) + _GLUE_DECL)
        ffi.set_source(
            name,
            program.source + _GLUE,
            include_dirs=[tmp],
            extra_compile_args=flags,
            libraries=[] if os.name == "nt" else ["m"],
        )
        try:
            built = ffi.compile(tmpdir=tmp, verbose=False)
        except Exception as e:  # cffi's VerificationError wraps the build tools' errors
            raise GrlError(_build_failure(e)) from None
        os.replace(built, path)  # whole or not at all: another process may be loading it


def _flags(program: CProgram) -> list[str]:
    level = "-O2" if program.source.count("\n") <= BIG else "-O1"
    return [level, *FLAGS, *([NATIVE] if _takes_native(tuple(compiler())) else [])]


@functools.cache
def _takes_native(cc: tuple[str, ...]) -> bool:
    """Whether the compiler `cc` accepts -march=native (gcc and clang on x86-64 and on
    most ARM; not every compiler or target): asked once a process, by preprocessing
    nothing."""
    if os.name == "nt":
        return False
    try:
        done = subprocess.run(
            [*cc, NATIVE, "-E", "-x", "c", os.devnull],
            capture_output=True,
            timeout=30,
        )
    except (OSError, subprocess.SubprocessError):
        return False
    return done.returncode == 0


@functools.cache
def _host() -> str:
    """What names this machine's CPU for the cache (a cache folder shared by machines of
    other CPUs must not hand one a library built for another): the model and feature
    lines of /proc/cpuinfo on Linux, the chip's name on macOS, the platform's processor
    elsewhere."""
    keys = ("model name", "flags", "Features", "CPU part")
    try:
        with open("/proc/cpuinfo") as f:
            lines = {line for line in f if line.split(":")[0].strip() in keys}
        return "".join(sorted(lines))
    except OSError:
        pass
    brand = ""
    if sys.platform == "darwin":  # one Mac's chip is not another's
        try:
            brand = subprocess.run(
                ["sysctl", "-n", "machdep.cpu.brand_string"],
                capture_output=True,
                text=True,
                timeout=10,
            ).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            pass
    return f"{platform.machine()} {platform.processor()} {brand}"


def _build_failure(e: Exception) -> str:
    """The one line a failed build is told in: the compiler's last line of output."""
    text = str(e).strip().splitlines()
    last = text[-1] if text else type(e).__name__
    cc = " ".join(compiler())
    if re.search(r"No such file|not found|cannot find", str(e)):
        return f'Runtime(backend="c") could not run the C compiler ({cc}): {last}'
    return (
        f"the C compiler ({cc}) failed on the program's C (if it compiles other C, this is "
        f"a bug in grl's C back end): {last}"
    )


def _declarations(header: str) -> str:
    """The header as cffi's cdef reads it: no preprocessor lines."""
    return "\n".join(line for line in header.splitlines() if not line.lstrip().startswith("#"))
