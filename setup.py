"""The REPL's folder `repl/` installs as the package `grl_repl` (DESIGN.md: never a bare
top-level `repl`); everything else is in pyproject.toml."""

from setuptools import find_namespace_packages, setup

setup(
    # the data folders (examples, worlds, profiles) are packages of their own: no warning
    packages=[
        *find_namespace_packages(include=["grl", "grl.*"], exclude=["*.__pycache__"]),
        "grl_repl",
    ],
    package_dir={"grl_repl": "repl"},
)
