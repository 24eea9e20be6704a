"""The REPL's folder `repl/` installs as the package `grl_repl` (DESIGN.md: never a bare
top-level `repl`); everything else is in pyproject.toml."""

from setuptools import find_packages, setup

setup(
    packages=[*find_packages(include=["grl", "grl.*"]), "grl_repl"],
    package_dir={"grl_repl": "repl"},
)
